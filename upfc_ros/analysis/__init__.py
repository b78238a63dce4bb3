"""Analysis of recorded runs: pure numpy/scipy functions on arrays ``(t, y)``."""

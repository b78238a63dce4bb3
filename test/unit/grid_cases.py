"""Small inline cases for the grid tests (not shipped as case files)."""

from __future__ import annotations

from upfc_ros.grid import parse_case


def classical_smib(D: float = 0.0, with_upfc: bool = False):
    """Lossless classical machine - two parallel lines - infinite bus.

    E' behind x'd = 0.3, xt = 0.1, lines 0.5 || 0.5, no loads, no charging: the
    electrical power is exactly ``E' V sin(delta) / 0.65``.
    """
    data = {
        "name": "classical_smib", "f0_hz": 60.0,
        "buses": [{"name": "T", "type": "pv", "v": 1.0}, {"name": "M", "type": "pq"},
                  {"name": "INF", "type": "slack", "v": 1.0}],
        "transformers": [{"name": "XT", "from": "T", "to": "M", "x": 0.1}],
        "lines": [{"name": "L1", "from": "M", "to": "INF", "x": 0.5},
                  {"name": "L2", "from": "M", "to": "INF", "x": 0.5}],
        "generators": [
            {"name": "G", "bus": "T", "p": 0.8, "model": "classical", "H": 4.0, "D": D, "xd_prime": 0.3},
            {"name": "I", "bus": "INF", "model": "infinite"},
        ],
    }
    if with_upfc:
        data["upfcs"] = [{"name": "U", "bus": "M", "line": "L1"}]
    return parse_case(data, "classical_smib")

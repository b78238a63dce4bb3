"""The soak of ``bench/bench_soak.py`` in short (issue 16): SIGKILL + restart cycles of
each controller of a live lockstep graph (real processes), with the bench's own figures
read back from its JSON. Lockstep, so that the machine's load slows the run but cannot
starve the controllers into failing safe (a real-time graph on a 2-core machine at load
15 does that without any kill)."""
from __future__ import annotations

import json
import subprocess
import sys
from pathlib import Path

import pytest

pytestmark = [pytest.mark.ros, pytest.mark.slow]
REPO = Path(__file__).resolve().parents[2]
CYCLES = 5


@pytest.mark.timeout(600)
def test_kill_restart_cycles_of_each_controller_leave_the_plant_stepping(tmp_path):
    out = tmp_path / "soak.json"
    # a stall: a gap between two states beyond the plant's waits for the two killed
    # controllers (1 s each, in turn) plus the hold time; a restart may take a minute to
    # join on a loaded machine (its Python start-up)
    r = subprocess.run([sys.executable, str(REPO / "bench" / "bench_soak.py"), "--cycles", str(CYCLES),
                        "--mode", "lockstep", "--hold-time", "0.5", "--retake-timeout", "120", "--json", str(out)],
                       capture_output=True, text=True, timeout=580)
    assert out.exists(), r.stdout + r.stderr
    f = json.loads(out.read_text())
    assert f["cycles"] == CYCLES and f["controllers"] == ["regulator", "damper"], f
    assert f["not_retaken"] == 0, f["not_retaken_cycles"]          # every restart took its channels back
    assert f["plant_alive"] and f["diverged_events"] == 0 and f["non_finite_states"] == 0, f
    assert f["stall_threshold_s"] == 2.5 and f["stalls"] == 0 and f["max_gap_ms"] < 2500, f
    # the longest gaps are reported with their steps, the first being the longest
    assert f["longest_gaps"][0]["gap_ms"] == f["max_gap_ms"] and len(f["longest_gaps"]) == 5, f
    # it stepped on between the kills: a retake counts only in diagnostics of a step 1.5
    # hold times (750 steps) past its kill, so each cycle adds at least that many states
    # (how many more depends on the machine's speed while the restarts start up)
    assert f["states"] + f["states_lost_by_watcher"] > 750 * CYCLES, f
    assert f["rss_growth_mb"] < 10.0, f
    assert r.returncode == 0 and "goals met" in r.stdout, r.stdout + r.stderr

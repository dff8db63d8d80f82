"""The example scripts run: a PNG plot, and a Monte Carlo over a Dask cluster."""

from __future__ import annotations

import os
import struct
import subprocess
import sys
from pathlib import Path

import pytest

EXAMPLES = Path(__file__).resolve().parents[1] / "examples"
EXAMPLE = EXAMPLES / "plot_flight.py"


def test_plot_flight_example_writes_a_png(tmp_path):
    out = tmp_path / "flight.png"
    env = {k: v for k, v in os.environ.items() if k not in ("DISPLAY", "MPLBACKEND")}
    p = subprocess.run([sys.executable, str(EXAMPLE), str(out)], capture_output=True, text=True,
                       env=env, cwd=tmp_path, timeout=300)
    assert p.returncode == 0, p.stderr
    assert p.stdout.startswith("apogee ") and str(out) in p.stdout
    data = out.read_bytes()
    assert data[:8] == b"\x89PNG\r\n\x1a\n"
    width, height = struct.unpack(">II", data[16:24])
    assert (width, height) == (880, 990)  # figsize 8 × 9 in at 110 dpi
    assert len(data) > 20_000  # three panels of curves, not a blank canvas
    assert [f.name for f in tmp_path.iterdir()] == ["flight.png"]  # no temporary left


def test_dask_montecarlo_example_merges_shards_from_worker_processes_exactly(tmp_path):
    pytest.importorskip("dask.distributed", reason="dask.distributed is not installed (pip install distributed)")
    p = subprocess.run(
        [sys.executable, str(EXAMPLES / "dask_montecarlo.py"), "--samples", "600", "--shards", "5",
         "--workers", "2"],
        capture_output=True, text=True, cwd=tmp_path, timeout=600,
    )
    assert p.returncode == 0, p.stdout + p.stderr
    lines = p.stdout.splitlines()
    assert lines[0].startswith("600 flights in 5 shards on 2 process workers: "), p.stdout
    assert lines[1].startswith("apogee 7"), p.stdout
    assert lines[-1] == "merged shards == whole run, bit for bit"

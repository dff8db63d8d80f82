"""Reports how long hydrostage calls take from Python (a figure, not a test).

    python crates/hydrostage-py/examples/timing.py

Median of repeated calls on the Table 1 rocket: simulate with Euler (full record as NumPy
arrays) and with dopri5, a 101-point sweep, and the overhead of reading the rocket.
"""

from __future__ import annotations

import statistics
import time

import numpy as np

import hydrostage


def median_s(f, repeat: int) -> float:
    f()  # warm up
    times = []
    for _ in range(repeat):
        t = time.perf_counter()
        f()
        times.append(time.perf_counter() - t)
    return statistics.median(times)


def main() -> None:
    r = hydrostage.presets.table1()
    text = hydrostage.presets.TABLE1_TOML
    rows = [
        ("Rocket.from_toml(Table 1 text)", lambda: hydrostage.Rocket.from_toml(text), 200),
        ("simulate, Euler dt = 0.0005 s (29 061 steps, 16 339 + 12 857 samples)",
         lambda: hydrostage.simulate(r), 30),
        ("simulate, dopri5", lambda: hydrostage.simulate(r, integrator="dopri5"), 200),
        ("simulate, refined model, dopri5",
         lambda: hydrostage.simulate(r, model="refined", integrator="dopri5"), 100),
        ("sweep, 101 points of DP, Euler",
         lambda: hydrostage.sweep(r, {"check_valve.pressure_difference": np.linspace(2e5, 6e5, 101)}), 5),
        ("sweep, 101 points of DP, dopri5",
         lambda: hydrostage.sweep(r, {"check_valve.pressure_difference": np.linspace(2e5, 6e5, 101)},
                                  integrator="dopri5"), 20),
    ]
    for name, f, repeat in rows:
        print(f"{median_s(f, repeat) * 1e3:9.3f} ms  {name}  (median of {repeat})")


if __name__ == "__main__":
    main()

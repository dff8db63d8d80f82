"""Simulate the paper's Table 1 rocket and plot its flight with matplotlib.

    python crates/hydrostage-py/examples/plot_flight.py [OUT.png]

Height, velocity and acceleration of every branch over time (the upper stage, and the spent
first stage after separation), with the events marked. Writes OUT.png (default
``table1-flight.png``); uses the Agg backend when there is no display.
"""

from __future__ import annotations

import os
import sys
import tempfile

import matplotlib

if not os.environ.get("DISPLAY") and not os.environ.get("MPLBACKEND"):
    matplotlib.use("Agg")

import matplotlib.pyplot as plt  # noqa: E402

import hydrostage  # noqa: E402

LABELS = {"main": "upper stage (main)", "spent-stage-1": "first stage, spent"}


def main(out: str) -> None:
    rocket = hydrostage.presets.table1()
    flight = hydrostage.simulate(rocket)
    s = flight.summary

    fig, axes = plt.subplots(3, 1, figsize=(8, 9), sharex=True)
    rows = [("height_m", "height, m"), ("velocity_m_s", "velocity, m/s"),
            ("acceleration_m_s2", "acceleration, m/s²")]
    for name, branch in flight.branches.items():
        for ax, (key, _) in zip(axes, rows):
            ax.plot(branch.time_s, getattr(branch, key), label=LABELS.get(name, name))
    for ax, (_, label) in zip(axes, rows):
        ax.set_ylabel(label)
        ax.grid(True, alpha=0.3)
    for event in flight.events:
        # A separation is an event of both bodies: mark it once, on the upper stage's.
        if event["kind"] in ("Apogee", "Landing") or (
            event["kind"] == "Separation" and event["branch"] == "main"
        ):
            axes[0].plot(event["time_s"], event["height_m"], "k.", ms=6)
            axes[0].annotate(event["kind"], (event["time_s"], event["height_m"]),
                             textcoords="offset points", xytext=(4, 4), fontsize=8)
    axes[0].legend(loc="upper right")
    axes[2].set_xlabel("time, s")
    # The boost lasts a few tenths of a second at hundreds of m/s²: a symmetric log scale
    # shows it and the coast's -g plus drag together.
    axes[2].set_yscale("symlog", linthresh=20)
    sep = s["separation"]
    fig.suptitle(
        f"{s['rocket']}: apogee {s['apogee_m']:.2f} m at {s['apogee_time_s']:.2f} s "
        f"(measured 76.67 ± 0.62 m)\n"
        f"model {s['model']}, {s['integrator']} dt = {s['dt_s']} s; "
        f"separation at {sep['time_s']:.3f} s, {sep['height_m']:.2f} m",
        fontsize=10,
    )
    fig.tight_layout()
    # Written atomically: a temporary file beside the target, then renamed.
    directory = os.path.dirname(os.path.abspath(out))
    with tempfile.NamedTemporaryFile(dir=directory, suffix=".png.tmp", delete=False) as tmp:
        fig.savefig(tmp, format="png", dpi=110)
    os.replace(tmp.name, out)
    print(f"apogee {s['apogee_m']:.2f} m; wrote {out}")


if __name__ == "__main__":
    main(sys.argv[1] if len(sys.argv) > 1 else "table1-flight.png")

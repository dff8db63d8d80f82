"""The Python half of scripts/compare-outputs: runs the package `hydrostage` that is first
on sys.path (one revision's build, put there with PYTHONPATH) through a fixed battery and
writes every answer to files in OUT_DIR, for a byte-for-byte comparison with another
revision's files.

    python python-battery.py EXAMPLES_DIR OUT_DIR

Floats are written with repr() (the shortest text that reads back as the same double, so
full precision) and NumPy arrays as their raw bytes (tobytes(), with dtype and shape in a
header line), so any change of a bit shows. Nothing here depends on the clock.
"""

import json
import os
import sys

import numpy as np

import hydrostage

EXAMPLES, OUT = sys.argv[1], sys.argv[2]
os.makedirs(OUT, exist_ok=True)


def dump_array(f, label, a):
    """A header line (label, dtype, shape, byte count), the raw bytes, a newline."""
    a = np.ascontiguousarray(a)
    raw = a.tobytes()
    f.write(f"{label} {a.dtype.str} {a.shape} {len(raw)}\n".encode())
    f.write(raw)
    f.write(b"\n")


def dump_value(f, label, v):
    """A scalar, string, list or dict as text: JSON with repr-exact floats (json uses
    float.__repr__), keys in their own order (the order is part of the answer)."""
    f.write(f"{label} {json.dumps(v)}\n".encode())


def rockets():
    """The built-in Table 1 rocket and every example file, by a short name."""
    out = [("builtin", hydrostage.presets.table1())]
    for name in sorted(os.listdir(EXAMPLES)):
        if name.endswith(".toml"):
            out.append((name[:-5], hydrostage.Rocket.from_toml(os.path.join(EXAMPLES, name))))
    return out


def simulate_all():
    """simulate() of every rocket under both models and both integrators: the summary, the
    events and every array of every branch."""
    for rname, rocket in rockets():
        with open(os.path.join(OUT, f"rocket-{rname}.txt"), "wb") as f:
            # The rocket itself as the package gives it back.
            dump_value(f, "to_toml", rocket.to_toml())
            dump_value(f, "to_dict", rocket.to_dict())
            dump_value(f, "name", rocket.name)
            dump_value(f, "stages", [rocket.stage_count, rocket.stage_names])
            dump_value(f, "model/integrator", [rocket.model, rocket.integrator, rocket.is_table1])
            dump_value(f, "repr", repr(rocket))
        for model in ("chang-weng", "refined"):
            for integrator in ("euler", "dopri5"):
                flight = hydrostage.simulate(rocket, model=model, integrator=integrator)
                path = os.path.join(OUT, f"simulate-{rname}-{model}-{integrator}.bin")
                with open(path, "wb") as f:
                    dump_value(f, "summary", flight.summary)
                    dump_value(f, "events", flight.events)
                    dump_value(f, "apogee_m", flight.apogee_m)
                    dump_value(f, "warnings", flight.warnings)
                    dump_value(f, "repr", repr(flight))
                    for bname, branch in flight.branches.items():
                        dump_value(f, f"branch {bname}", [branch.name, branch.stage_count, len(branch)])
                        for key in sorted(vars(branch)):
                            value = getattr(branch, key)
                            if isinstance(value, np.ndarray):
                                dump_array(f, f"{bname}.{key}", value)


def studies():
    """A sweep (one axis and a grid), a seeded Monte Carlo and optimize (one and two
    variables), every field of each result."""
    r = hydrostage.presets.table1()
    with open(os.path.join(OUT, "studies.bin"), "wb") as f:
        for label, axes, settings in [
            ("sweep-1d", {"stage.1.water_volume": np.linspace(0.0003, 0.0012, 7)}, {}),
            (
                "sweep-grid",
                {"stage.*.pressure": [6e5, 7e5, 8.104e5], "check_valve.pressure_difference": [2e5, 3e5]},
                {"integrator": "dopri5"},
            ),
            ("sweep-refined", {"stage.2.water_volume": [0.0001, 0.00012, 0.0002, 0.0009]}, {"model": "refined"}),
        ]:
            s = hydrostage.sweep(r, axes, **settings)
            dump_value(f, f"{label}.columns", s.columns)
            dump_value(f, f"{label}.shape", list(s.shape))
            dump_value(f, f"{label}.errors", s.errors)
            for k, v in s.axes.items():
                dump_array(f, f"{label}.axes.{k}", v)
            dump_array(f, f"{label}.values", s.values)
            for k, v in s.figures.items():
                dump_array(f, f"{label}.figures.{k}", v)
            for k in ("ok", "no_lift_off", "no_separation"):
                dump_array(f, f"{label}.{k}", getattr(s, k))
            dump_value(f, f"{label}.best", list(s.best()))

        mc = hydrostage.monte_carlo(
            r,
            {
                "stage.*.pressure": hydrostage.normal(810400, 5000),
                "stage.1.water_volume": hydrostage.uniform(0.00055, 0.00065),
                "check_valve.pressure_difference": hydrostage.truncated_normal(
                    3.75 * 101325, 10000, 3.3e5, 4.2e5
                ),
            },
            samples=120,
            seed=11,
            dt=0.001,
        )
        for k in (
            "samples", "succeeded", "failures", "invalid_inputs", "no_lift_off_count",
            "no_separation_count", "first_failure", "seed", "percentile_relative_accuracy",
            "columns", "stats", "input_stats", "errors",
        ):
            dump_value(f, f"mc.{k}", getattr(mc, k))
        dump_array(f, "mc.values", mc.values)
        for k, v in mc.figures.items():
            dump_array(f, f"mc.figures.{k}", v)
        for k in ("ok", "no_lift_off", "no_separation"):
            dump_array(f, f"mc.{k}", getattr(mc, k))

        for label, bounds, kw in [
            ("opt-1", {"stage.1.water_volume": (0.0003, 0.0012)}, {}),
            (
                "opt-2",
                {"stage.1.water_volume": (0.0003, 0.0012), "check_valve.pressure_difference": (1e5, 5e5)},
                {"max_iterations": 25, "dt": 0.001},
            ),
        ]:
            o = hydrostage.optimize(r, bounds, **kw)
            for k in ("x", "objective", "columns", "evaluations", "iterations", "method",
                      "converged", "summary"):
                dump_value(f, f"{label}.{k}", getattr(o, k))
            dump_array(f, f"{label}.path_x", o.path_x)
            dump_array(f, f"{label}.path_objective", o.path_objective)
            dump_value(f, f"{label}.rocket", o.rocket.to_toml())

        # Errors are answers too: their class and message.
        for label, call in [
            ("bad-value", lambda: hydrostage.Rocket.from_toml("[[stage]]\ndry_mass = \"3 L\"\n")),
            ("bad-path", lambda: r.get("stage.9.water_volume")),
        ]:
            try:
                call()
                dump_value(f, f"error.{label}", None)
            except Exception as e:  # noqa: BLE001 - the message is what is compared
                dump_value(f, f"error.{label}", [type(e).__name__, str(e)])
        dump_value(f, "FIGURES", list(hydrostage.FIGURES))


simulate_all()
studies()
print(f"python battery: hydrostage {hydrostage.__version__} from {os.path.dirname(hydrostage.__file__)}")

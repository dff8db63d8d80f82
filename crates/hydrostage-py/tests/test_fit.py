"""hydrostage.fit against the CLI and on data the model made.

`fit(...).to_dict()` and `hydrostage fit --format json` come from the same library calls
with the same settings, and serde_json writes floats that read back bit for bit, so they
are compared for equality. The synthetic records are Table 1's stage 1 on the stand at a
known discharge coefficient (0.85), with seeded white noise of 1 N; the fit must find it
within 3 of its reported standard deviations (a 0.3 % chance to fail for an honest σ; the
seeds are fixed).
"""

from __future__ import annotations

import json
import math

import numpy as np
import pytest

import hydrostage

APOGEE = ["--vary", "stage.*.drag_coefficient=0.2..1.2", "--observed", "apogee_m=76.67±0.62",
          "--model", "chang-weng", "--integrator", "dopri5"]


@pytest.fixture(scope="module")
def records():
    """Two records of Table 1's stage 1 at C_d = 0.85 (refined model, dopri5), sampled at
    the test stands' 1652 Hz from 0.4 s before the release, with 1 N of noise (seeds 1, 2).
    Each sample is the curve's mean over its sample interval, the averaging chain the fit
    compares with (a point sample differs from it by the curve's curvature, which at the
    model's sharp start-up is more than the 1 N of noise)."""
    d = hydrostage.presets.table1().to_dict()
    d["stage"][0]["discharge_coefficient"] = 0.85
    test = hydrostage.thrust(hydrostage.Rocket(d), integrator="dopri5")
    dt = 1 / 1652
    t = np.arange(-0.4, test.time_s[-1], dt)
    x, f = np.asarray(test.time_s), np.asarray(test.thrust_n)
    area = np.concatenate([[0.0], np.cumsum(0.5 * (f[1:] + f[:-1]) * np.diff(x))])

    def integral(to):
        # The exact integral of the piecewise-linear curve from its start (0 before it).
        to = np.clip(to, x[0], x[-1])
        i = np.clip(np.searchsorted(x, to, side="right") - 1, 0, len(x) - 2)
        h = to - x[i]
        slope = (f[i + 1] - f[i]) / (x[i + 1] - x[i])
        return area[i] + f[i] * h + 0.5 * slope * h * h

    clean = (integral(t + dt / 2) - integral(t - dt / 2)) / dt
    return [
        hydrostage.ThrustRecord.from_arrays(
            t, clean + np.random.default_rng(seed).normal(0.0, 1.0, t.size), name=f"s{seed}"
        )
        for seed in (1, 2)
    ]


def test_the_apogee_fit_is_the_cli_json(cli):
    expected = json.loads(cli("fit", *APOGEE, "--format", "json").stdout)
    f = hydrostage.fit(
        vary={"stage.*.drag_coefficient": (0.2, 1.2)},
        observed={"apogee_m": (76.67, 0.62)},
        model="chang-weng",
        integrator="dopri5",
    )
    assert f.to_dict() == expected
    (p,) = f.parameters
    assert (p.path, p.value, p.std) == (
        "stage.*.drag_coefficient",
        expected["parameters"][0]["value"],
        expected["parameters"][0]["std"],
    )
    assert p.identifiable and f.well_posed and f.converged
    assert f.observed[0]["figure"] == "apogee_m" and f.records == [] and f.predicted is None
    assert f.chi_square == expected["chi_square"] and f.warnings == expected["warnings"]
    # The CLI's text forms give the same fit.
    g = hydrostage.fit(None, ["stage.*.drag_coefficient=0.2..1.2"], ["apogee_m=76.67±0.62"],
                       model="chang-weng", integrator="dopri5")
    assert g.to_dict() == expected


def test_the_thrust_fit_is_the_cli_json(records, cli, tmp_path):
    paths = []
    for r in records:
        path = tmp_path / f"{r.name}.csv"
        path.write_text("time_s,thrust_n\n" + "".join(
            f"{float(a)!r},{float(b)!r}\n" for a, b in zip(r.time_s, r.thrust_n)))
        paths.append(path)
    expected = json.loads(cli("fit", "--vary", "stage.1.discharge_coefficient=0.5..1",
                              "--thrust-records", *paths, "--integrator", "dopri5",
                              "--format", "json").stdout)
    f = hydrostage.fit(vary=["stage.1.discharge_coefficient=0.5..1"], thrust_records=paths,
                       integrator="dopri5")
    assert f.to_dict() == expected
    assert f.model == "refined"


def test_a_thrust_fit_recovers_the_discharge_coefficient(records):
    f = hydrostage.fit(vary=["stage.1.discharge_coefficient=0.5..1"], thrust_records=records,
                       integrator="dopri5")
    (p,) = f.parameters
    assert f.model == "refined" and f.integrator == "dopri5"
    assert 0 < p.std < 0.01 and abs(p.value - 0.85) < 3 * p.std, p
    assert f.well_posed and p.identifiable and p.note is None
    assert [r["name"] for r in f.records] == ["s1", "s2"]
    assert f.predicted["after"]["impulse_n_s"] > 0
    # The noise put in, estimated within 10 %.
    assert abs(f.weights["curve_sd_n"] - 1.0) < 0.1, f.weights


def test_the_drag_is_not_identifiable_on_the_stand(records):
    f = hydrostage.fit(
        vary={"stage.1.discharge_coefficient": (0.5, 1.0), "stage.1.drag_coefficient": (0.2, 1.2)},
        thrust_records=records,
        integrator="dopri5",
    )
    cd, drag = f.parameters
    assert cd.identifiable and math.isfinite(cd.std)
    assert not drag.identifiable and drag.std == math.inf and drag.note
    assert f.to_dict()["parameters"][1]["std"] is None
    assert not f.well_posed and f.warnings


@pytest.mark.parametrize(
    "kwargs, key, words",
    [
        ({"observed": ["apogee_m=76.67±0.62"]}, "vary", "nothing to fit"),
        ({"vary": ["stage.1.drag_coefficient=0.2"], "observed": ["apogee_m=76±1"]}, "vary[0]",
         "PATH=MIN..MAX"),
        ({"vary": {"stage.1.colour": (0, 1)}, "observed": ["apogee_m=76±1"]}, "vary[0]",
         "stage.1.colour"),
        ({"vary": {"stage.3.drag_coefficient": (0.2, 1.2)}, "observed": ["apogee_m=76±1"]},
         "vary[0]", "stage"),
        ({"vary": {"stage.1.drag_coefficient": (1.2, 0.2)}, "observed": ["apogee_m=76±1"]},
         "vary[0]", "MIN < MAX"),
        ({"vary": ["simulation.dt=0.001..0.01"], "observed": ["apogee_m=76±1"]}, "vary[0]",
         "not how the flight"),
        ({"vary": ["stage.1.drag_coefficient=0.2..1.2"], "observed": ["apogee_m 76"]},
         "observed[0]", "FIGURE=VALUE±SD"),
        ({"vary": ["stage.1.drag_coefficient=0.2..1.2"], "observed": {"height_m": (76, 1)}},
         "observed[0]", "apogee_m"),
        ({"vary": ["stage.1.drag_coefficient=0.2..1.2"], "observed": {"apogee_m": (76, 0)}},
         "observed[0]", "> 0"),
        ({"vary": ["stage.1.drag_coefficient=0.2..1.2"]}, "observed", "nothing to fit to"),
        ({"vary": ["stage.1.drag_coefficient=0.2..1.2"], "observed": ["apogee_m=76±1"],
          "compare": "shape"}, "compare", "metrics"),
        ({"vary": ["stage.1.drag_coefficient=0.2..1.2"], "observed": ["apogee_m=76±1"],
          "compare": "metrics", "thrust_sd_n": 1.0}, "thrust_sd_n", "curve"),
        ({"vary": ["stage.1.drag_coefficient=0.2..1.2"], "observed": ["apogee_m=76±1"],
          "baseline": "cubic"}, "baseline", "linear"),
        ({"vary": ["stage.1.drag_coefficient=0.2..1.2"], "observed": ["apogee_m=76±1"],
          "max_iterations": 0}, "max_iterations", "1"),
    ],
)
def test_bad_input_names_the_argument(kwargs, key, words):
    with pytest.raises(hydrostage.RocketError) as e:
        hydrostage.fit(**kwargs)
    assert e.value.key == key, e.value
    assert words in str(e.value), e.value


def test_a_broken_record_names_its_line():
    text = "time_s,thrust_n\n0,1\n0.001,x\n"
    with pytest.raises(hydrostage.RocketError) as e:
        hydrostage.fit(vary=["stage.1.discharge_coefficient=0.5..1"], thrust_records=[text])
    assert e.value.line == 3, e.value


def test_wrong_kinds_are_type_errors():
    with pytest.raises(TypeError, match="vary"):
        hydrostage.fit(vary=3, observed=["apogee_m=76±1"])
    with pytest.raises(TypeError, match="observed"):
        hydrostage.fit(vary=["stage.1.drag_coefficient=0.2..1.2"], observed=76)
    with pytest.raises(TypeError, match="unknown setting"):
        hydrostage.fit(vary=["stage.1.drag_coefficient=0.2..1.2"], observed=["apogee_m=76±1"],
                       step=1)

"""Sweeps, optimisation and Monte Carlo: NumPy arrays that agree with single flights."""

from __future__ import annotations

import json
import math

import numpy as np
import pytest

import hydrostage
from conftest import EXAMPLES

FIGURES = list(hydrostage.FIGURES)


def figures_of(summary: dict) -> dict:
    """The study figures of a flight, from its CLI summary."""
    sep = summary["separation"]
    return {
        "apogee_m": summary["apogee_m"],
        "apogee_time_s": summary["apogee_time_s"],
        "max_velocity_m_s": summary["max_velocity_m_s"],
        "max_acceleration_m_s2": summary["max_acceleration_m_s2"],
        "flight_time_s": summary["flight_time_s"],
        "separation_time_s": float("nan") if sep is None else sep["time_s"],
    }


def same(a: float, b: float) -> bool:
    return a == b or (np.isnan(a) and np.isnan(b))


@pytest.fixture(scope="module")
def rocket():
    return hydrostage.presets.table1()


def test_figures_are_named_with_units():
    assert FIGURES == ["apogee_m", "apogee_time_s", "max_velocity_m_s", "max_acceleration_m_s2",
                       "flight_time_s", "separation_time_s"]


def test_one_axis_sweep_is_each_flight(rocket):
    water = np.linspace(0.0003, 0.0012, 7)
    s = hydrostage.sweep(rocket, {"stage.1.water_volume": water})
    assert s.shape == (7,) and s.columns == ["stage.1.water_volume"]
    assert s.values.shape == (7, 1) and np.array_equal(s.values[:, 0], water)
    assert np.array_equal(s.axes["stage.1.water_volume"], water)
    assert s.ok.all() and s.errors == []
    for name in FIGURES:
        assert s.figures[name].shape == (7,) and s.figures[name].dtype == np.float64
    assert s.apogee_m is s.figures["apogee_m"]
    for i, v in enumerate(water):
        one = figures_of(hydrostage.simulate(rocket.with_values({"stage.1.water_volume": v})).summary)
        for name in FIGURES:
            assert same(s.figures[name][i], one[name]), (i, name)
    index, best = s.best("apogee_m")
    assert best == s.apogee_m.max() and s.apogee_m[index] == best
    df = s.to_pandas()
    assert list(df.columns[:2]) == ["stage.1.water_volume", "apogee_m"] and len(df) == 7


def test_grid_is_row_major_with_failed_points_as_nan(rocket):
    pressures = [7e5, 8.104e5]
    dps = [2e5, -1.0, 3.8e5]
    s = hydrostage.sweep(
        rocket, {"stage.*.pressure": pressures, "check_valve.pressure_difference": dps}, dt=0.001
    )
    assert s.shape == (2, 3) and s.values.shape == (2, 3, 2)
    for i, p in enumerate(pressures):
        for j, dp in enumerate(dps):
            assert tuple(s.values[i, j]) == (p, dp)
            if dp < 0:
                assert not s.ok[i, j] and np.isnan(s.apogee_m[i, j])
                continue
            r = rocket.with_values({"stage.*.pressure": p, "check_valve.pressure_difference": dp})
            one = figures_of(hydrostage.simulate(r, dt=0.001).summary)
            assert s.ok[i, j] and s.apogee_m[i, j] == one["apogee_m"]
    # Flat indices, row-major: (0, 1) and (1, 1).
    assert [i for i, _ in s.errors] == [1, 4]
    assert all("check_valve.pressure_difference = -1" in m for _, m in s.errors)


def test_fixed_total_pair(rocket):
    pair = ("stage.1.water_volume", "stage.2.water_volume", 0.00072)
    s = hydrostage.sweep(rocket, {pair: [0.0005, 0.0006]})
    assert s.columns == ["stage.1.water_volume", "stage.2.water_volume"]
    assert np.array_equal(s.values[:, 1], 0.00072 - np.array([0.0005, 0.0006]))
    # 0.0006 + 0.00012 is the Table 1 rocket itself.
    assert s.apogee_m[1] == hydrostage.simulate(
        rocket.with_values({"stage.1.water_volume": 0.0006, "stage.2.water_volume": 0.00072 - 0.0006})
    ).apogee_m


def test_sweep_flags_no_separation(rocket):
    # A check valve that never lets go: the flight is a result with a warning.
    s = hydrostage.sweep(rocket, {"check_valve.pressure_difference": [3.8e5, 9e6]})
    assert s.ok.all()
    assert list(s.no_separation) == [False, True]
    assert np.isnan(s.separation_time_s[1]) and not np.isnan(s.separation_time_s[0])


def test_optimize_one_variable_brent(rocket):
    bounds = (0.0003, 0.0012)
    o = hydrostage.optimize(rocket, {"stage.1.water_volume": bounds})
    assert o.method == "brent" and o.converged
    x = o.x["stage.1.water_volume"]
    assert bounds[0] <= x <= bounds[1]
    assert o.columns == {"stage.1.water_volume": x}
    assert o.path_x.shape == (o.evaluations, 1) and o.path_objective.shape == (o.evaluations,)
    assert np.all((o.path_x >= bounds[0]) & (o.path_x <= bounds[1]))
    assert o.objective == o.path_objective.max()
    # The optimum's flight is the flight of the optimum rocket.
    assert o.rocket.get("stage.1.water_volume") == x
    assert o.summary == hydrostage.simulate(o.rocket).summary
    assert o.summary["apogee_m"] == o.objective
    # No point of a sweep over the bounds beats it by more than the Euler run's own noise:
    # apogee(water) is unimodal here (the sweep above), and dt = 0.0005 s steps make it
    # ragged at the 1e-3 m level; 0.01 m is the tolerance.
    s = hydrostage.sweep(rocket, {"stage.1.water_volume": np.linspace(*bounds, 31)})
    assert o.objective >= s.apogee_m.max() - 0.01
    # Minimising over the falling side (0.9 to 1.2 L: the sweep's last 11 points) finds its end.
    lo = hydrostage.optimize(rocket, {"stage.1.water_volume": (0.0009, 0.0012)}, goal="min")
    assert np.all(np.diff(s.apogee_m[20:]) < 0)
    assert lo.objective <= s.apogee_m[20:].min() + 0.01
    assert lo.objective == lo.path_objective.min()


def test_optimize_two_variables_nelder_mead(rocket):
    bounds = {"stage.1.water_volume": (0.0004, 0.0011), "stage.2.water_volume": (0.00005, 0.0004)}
    o = hydrostage.optimize(rocket, bounds, max_iterations=30)
    assert o.method == "nelder-mead"
    assert o.path_x.shape == (o.evaluations, 2)
    for (name, (lo, hi)) in bounds.items():
        assert lo <= o.x[name] <= hi
    assert o.objective == o.path_objective.max()
    assert o.objective > hydrostage.simulate(rocket).apogee_m  # Table 1 is not the optimum
    assert o.iterations <= 30


def test_monte_carlo_is_reproducible_and_each_sample_is_a_flight(rocket):
    uncertain = {
        "stage.*.pressure": hydrostage.normal(810_400, 5_000),
        "stage.1.water_volume": hydrostage.uniform(0.00055, 0.00065),
    }
    m = hydrostage.monte_carlo(rocket, uncertain, samples=24, seed=7)
    assert (m.samples, m.succeeded, m.failures) == (24, 24, 0)
    assert m.columns == ["stage.*.pressure", "stage.1.water_volume"]
    assert m.values.shape == (24, 2)
    assert np.all((m.values[:, 1] >= 0.00055) & (m.values[:, 1] <= 0.00065))
    for name in FIGURES:
        assert m.figures[name].shape == (24,)
    # Bit-identical for the same seed, whatever the chunk size; another seed differs.
    again = hydrostage.monte_carlo(rocket, uncertain, samples=24, seed=7, chunk_size=5)
    assert np.array_equal(m.values, again.values)
    assert np.array_equal(m.figures["apogee_m"], again.figures["apogee_m"])
    assert m.stats == again.stats
    other = hydrostage.monte_carlo(rocket, uncertain, samples=24, seed=8)
    assert not np.array_equal(m.values, other.values)
    # Sample k is the flight of its drawn inputs.
    for k in (0, 13):
        p, w = m.values[k]
        one = hydrostage.simulate(rocket.with_values({"stage.*.pressure": p, "stage.1.water_volume": w}))
        assert m.figures["apogee_m"][k] == one.apogee_m
    st = m.stats["apogee_m"]
    a = m.figures["apogee_m"]
    assert st["count"] == 24
    assert st["mean"] == pytest.approx(a.mean(), rel=1e-12)
    assert st["std"] == pytest.approx(a.std(ddof=1), rel=1e-9)
    assert (st["min"], st["max"]) == (a.min(), a.max())
    assert m.input_stats["stage.1.water_volume"]["count"] == 24
    lean = hydrostage.monte_carlo(rocket, uncertain, samples=24, seed=7, keep_samples=False)
    assert lean.values is None and lean.figures is None and lean.stats == m.stats


def _same_number(a, b):
    """JSON's null is Python's NaN; numbers otherwise equal exactly."""
    if b is None:
        return isinstance(a, float) and math.isnan(a)
    return a == b


def test_monte_carlo_landing_dispersion_is_the_cli_json(cli):
    # The same study through `hydrostage montecarlo --format json`: every figure of every
    # branch's `landing` equal (exact: the same library run), and the landing points kept
    # per sample are the ones the dispersion is of.
    path = EXAMPLES / "chang-weng-table1.toml"
    out = cli("montecarlo", path, "--samples", "60", "--seed", "2", "--integrator", "dopri5",
              "--vary", "stage.*.pressure=normal(810400,5000)",
              "--vary", "stage.1.water_volume=uniform(0.00055,0.00065)",
              "--format", "json").stdout
    expected = json.loads(out)["landing"]
    m = hydrostage.monte_carlo(
        hydrostage.Rocket.from_toml(path),
        {"stage.*.pressure": hydrostage.normal(810400, 5000),
         "stage.1.water_volume": hydrostage.uniform(0.00055, 0.00065)},
        samples=60, seed=2, integrator="dopri5",
    )
    assert list(m.landing) == list(expected) == ["main", "spent-stage-1"]
    for branch, e in expected.items():
        got = m.landing[branch]
        assert set(got) == set(e), branch
        for key, value in e.items():
            if isinstance(value, dict):
                for k, v in value.items():
                    assert _same_number(got[key][k], v), (branch, key, k)
            else:
                assert _same_number(got[key], value), (branch, key)
        points = m.landings[branch]
        assert points.shape == (60, 2)
        landed = ~np.isnan(points).any(axis=1)
        assert int(landed.sum()) == got["landed"] == got["flights"] == 60
        # The mean of the kept points: a plain mean against the exact one, to 1e-12 (or
        # 1e-12 m about the pad, where a vertical flight lands).
        mean = points[landed].mean(axis=0)
        assert abs(got["mean_x_m"] - mean[0]) <= 1e-12 * max(1.0, abs(mean[0]))
        assert abs(got["mean_y_m"] - mean[1]) <= 1e-12 * max(1.0, abs(mean[1]))
    lean = hydrostage.monte_carlo(
        hydrostage.Rocket.from_toml(path),
        {"stage.*.pressure": hydrostage.normal(810400, 5000)},
        samples=5, keep_samples=False,
    )
    assert lean.landings is None and lean.landing["main"]["flights"] == 5


def test_monte_carlo_counts_invalid_draws(rocket):
    # Water with a huge spread: some draws are negative or overfill the 2.5 L bottle.
    m = hydrostage.monte_carlo(
        rocket, {"stage.1.water_volume": hydrostage.normal(0.0006, 0.002)}, samples=40, seed=3
    )
    w = m.values[:, 0]
    bad = (w <= 0) | (w >= 0.0025)
    assert bad.any() and (~bad).any()
    assert m.invalid_inputs == m.failures == int(bad.sum())
    assert np.array_equal(~m.ok, bad)
    assert np.isnan(m.figures["apogee_m"][bad]).all()
    assert m.first_failure[0] == int(np.argmax(bad))
    assert "stage.1.water_volume" in m.first_failure[1]
    assert m.stats["apogee_m"]["count"] == m.succeeded
    # A failed sample flew no body: no landing point, and it is not among the flights.
    for branch, points in m.landings.items():
        assert np.isnan(points[bad]).all(), branch
        assert m.landing[branch]["flights"] == m.succeeded


def test_studies_take_the_simulate_settings(rocket):
    s = hydrostage.sweep(rocket, {"stage.1.water_volume": [0.0006]},
                         model="refined", integrator="dopri5")
    assert s.apogee_m[0] == hydrostage.simulate(rocket, model="refined", integrator="dopri5").apogee_m
    m = hydrostage.monte_carlo(rocket, {"stage.1.water_volume": hydrostage.uniform(0.0006, 0.0006)},
                               samples=2, dt=0.001)
    assert m.figures["apogee_m"][0] == hydrostage.simulate(rocket, dt=0.001).apogee_m

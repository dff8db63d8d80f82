"""Rockets and flights from Python: construction, round trips, the arrays and their units."""

from __future__ import annotations

import math
import pickle

import numpy as np
import pytest

import hydrostage
from conftest import EXAMPLES

BODY = ["time_s", "height_m", "velocity_m_s", "acceleration_m_s2", "mass_kg", "thrust_n",
        "drag_n", "jet_velocity_m_s", "mass_flow_kg_s", "x_m", "y_m", "z_m", "vx_m_s", "vy_m_s",
        "vz_m_s", "firing_stage"]
STAGES = ["stage_pressure_pa", "stage_water_volume_m3", "stage_air_volume_m3", "stage_phase"]

SODA = dict(
    name="2 L soda bottle",
    stage=[{
        "dry_mass": "120 g", "bottle_volume": "2 L", "water_volume": "700 mL",
        "pressure": "5 bar", "inner_area": 0.0085, "outer_area": 0.0087,
        "nozzle_area": "3.6 cm2", "drag_coefficient": 0.5,
    }],
)


@pytest.fixture(scope="module")
def table1_flight():
    return hydrostage.simulate(hydrostage.presets.table1())


def test_presets_table1_is_the_shipped_file():
    r = hydrostage.presets.table1()
    assert r == hydrostage.Rocket.from_toml(EXAMPLES / "chang-weng-table1.toml")
    assert r == hydrostage.Rocket.from_toml(str(EXAMPLES / "chang-weng-table1.toml"))
    assert hydrostage.presets.TABLE1_TOML == (EXAMPLES / "chang-weng-table1.toml").read_text()
    assert (r.name, r.stage_count, r.stage_names) == ("Chang & Weng, Table 1", 2, ["first", "second"])
    assert (r.model, r.integrator, r.is_table1) == ("chang-weng", "euler", True)
    # Table 1 as printed (docs/models/chang-weng.md), SI: 600 mL, 8 atm as 810 400 Pa, DP 3.75 atm.
    assert r.get("stage.1.water_volume") == 0.0006
    assert r.get("stage.*.pressure") == 810_400.0
    assert r.get("check_valve.pressure_difference") == 3.75 * 101_325.0


def test_keyword_and_dict_constructors_take_the_files_units():
    r = hydrostage.Rocket(**SODA)
    assert hydrostage.Rocket(SODA) == r == hydrostage.Rocket.from_dict(SODA)
    assert r.get("stage.1.dry_mass") == pytest.approx(0.12, rel=1e-15)
    assert r.get("stage.1.water_volume") == pytest.approx(0.0007, rel=1e-15)
    assert r.get("stage.1.pressure") == 5e5
    assert r.get("stage.1.nozzle_area") == pytest.approx(3.6e-4, rel=1e-15)
    # NumPy scalars and tuples are accepted as numbers and lists.
    np_soda = dict(SODA, stage=({**SODA["stage"][0], "drag_coefficient": np.float64(0.5)},))
    assert hydrostage.Rocket(np_soda) == r
    # Keywords override the dict's keys.
    assert hydrostage.Rocket(SODA, name="other").name == "other"


def test_round_trips_are_exact():
    for path in sorted(EXAMPLES.glob("*.toml")):
        r = hydrostage.Rocket.from_toml(path)
        assert hydrostage.Rocket.from_toml(r.to_toml()) == r, path
        assert hydrostage.Rocket(r.to_dict()) == r, path
        assert pickle.loads(pickle.dumps(r)) == r, path
    assert "pressure = 810400.0" in hydrostage.presets.table1().to_toml()


def test_with_values_and_with_settings_make_copies():
    r = hydrostage.presets.table1()
    r2 = r.with_values({"stage.1.bottle_volume": 0.003, "stage.1.water_volume": 0.001})
    assert (r2.get("stage.1.bottle_volume"), r2.get("stage.1.water_volume")) == (0.003, 0.001)
    assert r.get("stage.1.water_volume") == 0.0006 and r2 != r
    r3 = r.with_settings(model="refined", integrator="dopri5")
    assert (r3.model, r3.integrator) == ("refined", "dopri5")
    assert (r.model, r.integrator) == ("chang-weng", "euler")
    assert hydrostage.simulate(r, model="refined", integrator="dopri5").summary == \
        hydrostage.simulate(r3).summary
    assert "2 stages" in repr(r) and "chang-weng" in repr(r)


def test_branches_and_aliases(table1_flight):
    f = table1_flight
    assert list(f.branches) == ["main", "spent-stage-1"]
    assert f.branches["upper"] is f.branches["main"]
    assert f.branches["lower"] is f.branches["spent-stage-1"]
    assert "upper" in f.branches and "lower" in f.branches and "nope" not in f.branches
    with pytest.raises(KeyError, match="no branch 'stage-9'"):
        f.branches["stage-9"]
    single = hydrostage.simulate(hydrostage.Rocket(**SODA))
    assert list(single.branches) == ["main"]
    assert "lower" not in single.branches
    with pytest.raises(KeyError, match="'main'"):
        single.branches["lower"]


def test_arrays_have_one_shape_per_branch_and_si_units(table1_flight):
    f = table1_flight
    s = f.summary
    for name, b in f.branches.items():
        n = len(b)
        assert n > 100, name
        assert b.stage_count == 2
        for key in BODY:
            a = getattr(b, key)
            assert isinstance(a, np.ndarray) and a.shape == (n,), (name, key)
            assert not a.flags.writeable
        for key in STAGES:
            assert getattr(b, key).shape == (n, 2), (name, key)
        assert b.firing_stage.dtype.kind == "i"
        assert b.stage_phase.dtype.kind == "U"
        assert np.all(np.diff(b.time_s) > 0), name
        # A stage's slot is empty (NaN, phase "") exactly where it is not part of the body.
        absent = b.stage_phase == ""
        for key in STAGES[:3]:
            assert np.array_equal(np.isnan(getattr(b, key)), absent), (name, key)
        assert set(np.unique(b.stage_phase)) <= set(hydrostage._flight.PHASES) | {""}
        branch_summary = next(x for x in s["branches"] if x["branch"] == name)
        # The summary's figures are the record's, in the same units.
        assert b.height_m.max() == pytest.approx(branch_summary["apogee_m"], rel=1e-12)
        assert b.time_s[-1] == pytest.approx(branch_summary["end_time_s"], rel=1e-12)
        assert b.mass_kg.min() > 0 and np.all(np.diff(b.mass_kg) <= 1e-15)  # mass never rises
    upper, lower = f.branches["upper"], f.branches["lower"]
    # Before separation the main body holds both stages; after it, only stage 2 (upper).
    sep = s["separation"]["time_s"]
    before, after = upper.time_s < sep, upper.time_s > sep
    assert np.all(upper.stage_phase[before, 0] != "")
    assert np.all(upper.stage_phase[after, 0] == "") and np.all(upper.stage_phase[after, 1] != "")
    assert np.all(lower.stage_phase[:, 1] == "") and lower.time_s[0] == pytest.approx(sep)
    # Units: launch mass in kg = dry masses + 720 mL of water at 997 kg/m³ (+ the air).
    launch_mass = 0.195 + 0.174 + 0.00072 * 997
    assert upper.mass_kg[0] == pytest.approx(launch_mass, rel=1e-2)
    # Pressure in Pa absolute: 810 400 Pa at launch.
    assert upper.stage_pressure_pa[0, 0] == pytest.approx(810_400, rel=1e-12)
    assert upper.stage_water_volume_m3[0, 0] == pytest.approx(0.0006, rel=1e-12)
    # Velocity in m/s is the derivative of height in m: check it by the trapezoid rule
    # over the coast (the Euler step's own error bound: dt * max|a| ≈ 0.0005 * 12 m/s² per
    # second of flight, so 1e-2 m over the flight is generous and still catches a unit slip).
    coast = upper.time_s > 1.0
    t, h, v = upper.time_s[coast], upper.height_m[coast], upper.velocity_m_s[coast]
    integrated = h[0] + np.concatenate([[0], np.cumsum(np.diff(t) * (v[1:] + v[:-1]) / 2)])
    assert np.max(np.abs(integrated - h)) < 0.05


def test_events_are_the_summarys_per_branch(table1_flight):
    f = table1_flight
    kinds = [(e["branch"], e["kind"]) for e in f.events]
    assert ("main", "Separation") in kinds and ("spent-stage-1", "Landing") in kinds
    assert len(f.events) == sum(len(g["events"]) for g in f.summary["events"])
    for e in f.events:
        assert set(e) == {"branch", "kind", "stage", "time_s", "height_m", "velocity_m_s",
                          "x_m", "y_m", "speed_m_s"}
    apogee = next(e for e in f.events if e["kind"] == "Apogee" and e["branch"] == "main")
    assert apogee["height_m"] == f.apogee_m == f.summary["apogee_m"]
    assert f.warnings == []
    assert "Flight('Chang & Weng, Table 1'" in repr(f)


def test_to_pandas(table1_flight):
    pd = pytest.importorskip("pandas")
    df = table1_flight.to_pandas()
    assert isinstance(df, pd.DataFrame)
    assert len(df) == sum(len(b) for b in table1_flight.branches.values())
    assert list(df.columns[:3]) == ["branch", "time_s", "height_m"]
    for col in ["stage_1_pressure_pa", "stage_2_water_volume_m3", "stage_2_phase", "firing_stage"]:
        assert col in df.columns
    main = df[df.branch == "main"]
    assert np.array_equal(main.height_m.to_numpy(), table1_flight.branches["upper"].height_m)
    one = table1_flight.branches["lower"].to_pandas()
    assert len(one) == len(table1_flight.branches["lower"])


def test_a_rocket_that_does_not_lift_off_is_a_warning_not_an_error():
    heavy = dict(SODA, stage=[{**SODA["stage"][0], "dry_mass": "50 kg"}])
    f = hydrostage.simulate(hydrostage.Rocket(heavy), t_max=1.0)
    assert [w["kind"] for w in f.warnings] == ["NoLiftOff"]
    assert f.apogee_m == 0.0
    assert math.isfinite(f.summary["flight_time_s"])

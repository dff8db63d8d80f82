"""A launch tube and parachutes from Python: the dict keys, their study paths, their events,
the phase on the tube and the summary's new figures, each as the CLI gives them."""

from __future__ import annotations

import math

import numpy as np
import pytest

import hydrostage
from hydrostage import RocketError

#: The Table 1 rocket (as a dict) on a 15 mm launch tube 30 cm long, a 35 cm canopy on the
#: first stage (out 0.3 s after the separation) and a 30 cm one on the second (at apogee).
TUBE = {"tube_outer_diameter": "15 mm", "tube_length": "30 cm"}
LOWER_CHUTE = {"drag_coefficient": 1.5, "diameter": "35 cm", "deploy": "separation",
               "delay": "0.3 s"}
UPPER_CHUTE = {"drag_coefficient": 1.5, "diameter": "30 cm"}
#: One standard atmosphere, Pa.
ATM = 101_325.0


def with_tube_and_chutes(base: dict) -> dict:
    d = dict(base, launcher=dict(TUBE))
    d["stage"] = [dict(base["stage"][0], parachute=dict(LOWER_CHUTE)),
                  dict(base["stage"][1], parachute=dict(UPPER_CHUTE))]
    return d


@pytest.fixture(scope="module")
def table1_dict():
    return hydrostage.presets.table1().to_dict()


@pytest.fixture(scope="module")
def rocket(table1_dict):
    return hydrostage.Rocket(with_tube_and_chutes(table1_dict))


@pytest.fixture(scope="module")
def flight(rocket):
    return hydrostage.simulate(rocket)


def test_the_dict_keys_are_the_rocket_files(rocket, table1_dict, tmp_path):
    # Units as written, SI inside.
    assert rocket.get("launcher.tube_length") == pytest.approx(0.3, rel=1e-15)
    assert rocket.get("launcher.tube_outer_area") == pytest.approx(math.pi * 0.0075**2, rel=1e-12)
    assert rocket.get("launcher.gas_volume") == 0.0  # the default
    assert rocket.get("stage.1.parachute.area") == pytest.approx(math.pi * 0.175**2, rel=1e-12)
    assert rocket.get("stage.2.parachute.area") == pytest.approx(math.pi * 0.15**2, rel=1e-12)
    assert rocket.get("stage.1.parachute.delay") == pytest.approx(0.3, rel=1e-15)
    assert rocket.get("stage.2.parachute.delay") == 0.0  # the default
    assert rocket.get("stage.2.parachute.inflation_time") == 0.2  # the default
    # The same rocket as a file, as SI data and through pickling's TOML.
    path = tmp_path / "r.toml"
    path.write_text(rocket.to_toml())
    assert hydrostage.Rocket.from_toml(path) == rocket
    assert hydrostage.Rocket(rocket.to_dict()) == rocket
    assert hydrostage.Rocket(table1_dict) != rocket
    # A study value set in place.
    r2 = rocket.with_values({"stage.2.parachute.area": 0.1, "launcher.tube_length": 0.2})
    assert (r2.get("stage.2.parachute.area"), r2.get("launcher.tube_length")) == (0.1, 0.2)


def test_the_summary_is_the_cli_json(rocket, flight, tmp_path, cli_json):
    path = tmp_path / "tube.toml"
    path.write_text(rocket.to_toml())
    assert flight.summary == cli_json(path)


def test_the_tube_and_parachute_events(flight):
    by_branch = {}
    for e in flight.events:
        by_branch.setdefault(e["branch"], []).append(e)
    main = by_branch["main"]
    kinds = [e["kind"] for e in main]
    exit_ = next(e for e in main if e["kind"] == "LaunchTubeExit")
    assert kinds.index("LiftOff") < kinds.index("LaunchTubeExit") < kinds.index("WaterDepleted")
    # The nozzle leaves the tube once the rocket has risen the tube's 0.3 m, at a pressure
    # between the launch pressure (810 400 Pa) and the air's.
    assert exit_["height_m"] == pytest.approx(0.3, abs=1e-3)
    assert exit_["stage"] is None
    assert ATM < exit_["pressure_pa"] < 810_400.0
    assert [e for e in flight.events if "pressure_pa" in e] == [exit_]
    # Each parachute on the body that carries it, named by its stage; open after the
    # default inflation time of 0.2 s.
    separation = next(e for e in main if e["kind"] == "Separation")["time_s"]
    apogee = next(e for e in main if e["kind"] == "Apogee")["time_s"]
    for branch, stage, deployed_at in [("main", 2, apogee), ("spent-stage-1", 1, separation + 0.3)]:
        events = by_branch[branch]
        deployed = next(e for e in events if e["kind"] == "ParachuteDeployed")
        opened = next(e for e in events if e["kind"] == "ParachuteOpen")
        assert (deployed["stage"], opened["stage"]) == (stage, stage), branch
        assert deployed["time_s"] == pytest.approx(deployed_at, abs=1e-3), branch
        assert opened["time_s"] - deployed["time_s"] == pytest.approx(0.2, abs=1e-3), branch


def test_the_launch_tube_phase(flight):
    assert "launch-tube" in hydrostage._flight.PHASES
    main = flight.branches["main"]
    events = {e["kind"]: e["time_s"] for e in flight.events if e["branch"] == "main"}
    on_tube = main.stage_phase[:, 0] == "launch-tube"
    assert on_tube.any()
    # Stage 1 is on the tube from lift-off to the tube's exit, and only then.
    t = main.time_s[on_tube]
    assert t.min() >= events["LiftOff"] - 1e-12 and t.max() <= events["LaunchTubeExit"] + 1e-12
    # The phase's code is its label's index, as in the DataFrame.
    df = main.to_pandas()
    assert (df["stage_1_phase"] == "launch-tube").sum() == on_tube.sum()


def test_the_new_figures(flight, table1_dict):
    s = flight.summary
    peak, over_1ms = s["max_acceleration_m_s2"], s["max_acceleration_1ms_m_s2"]
    # Euler moves the velocity by a·dt a step, so a mean over 1 ms is a mean of the samples'
    # accelerations: at most their largest.
    assert 0.0 < over_1ms <= peak
    assert flight.max_acceleration_1ms_m_s2 == over_1ms
    for b in s["branches"]:
        assert isinstance(b["max_acceleration_1ms_m_s2"], float), b
        assert (b["landing_speed_m_s"] is not None) == b["landed"], b
    speeds = flight.landing_speeds_m_s
    assert set(speeds) == {"main", "spent-stage-1"}
    # Under its 30 cm canopy the upper stage (174 g dry) lands at its terminal speed
    # sqrt(2 m g / (rho C_D A)): between the canopy's drag area alone and that plus the
    # bottle's (C_D 0.55, 0.00369 m²), within 3 % for the step and the approach.
    rho, g = table1_dict["environment"]["air_density"], table1_dict["environment"]["gravity"]
    canopy = 1.5 * math.pi * 0.15**2

    def terminal(area):
        return math.sqrt(2 * 0.174 * g / (rho * area))

    assert 0.97 * terminal(canopy + 0.55 * 0.00369) < speeds["main"] < 1.03 * terminal(canopy)
    # Without parachutes it falls several times faster.
    bare = hydrostage.simulate(hydrostage.Rocket(table1_dict))
    assert bare.landing_speeds_m_s["main"] > 3 * speeds["main"]
    assert not any(e["kind"].startswith(("Parachute", "LaunchTube")) for e in bare.events)


def test_studies_take_the_tube_and_parachute_paths(rocket):
    s = hydrostage.sweep(rocket, {"launcher.tube_length": [0.1, 0.3, 0.5]})
    direct = [hydrostage.simulate(rocket.with_values({"launcher.tube_length": x})).apogee_m
              for x in (0.1, 0.3, 0.5)]
    np.testing.assert_array_equal(s.figures["apogee_m"], direct)
    s = hydrostage.sweep(rocket, {"stage.*.parachute.drag_coefficient": [1.0, 2.0]})
    assert not np.isnan(s.figures["flight_time_s"]).any()
    # A bigger canopy: a slower fall, a longer flight.
    assert s.figures["flight_time_s"][1] > s.figures["flight_time_s"][0]


@pytest.mark.parametrize(
    "path", ["launcher.tube_length", "stage.1.parachute.area", "stage.*.parachute.delay"]
)
def test_paths_to_what_the_rocket_lacks_are_errors(path):
    table1 = hydrostage.presets.table1()
    with pytest.raises(RocketError) as e:
        table1.get(path)
    assert ("launch tube" if path.startswith("launcher") else "parachute") in str(e.value)
    # Refused before flying, by every study, with the same message.
    for study in (lambda: hydrostage.sweep(table1, {path: [0.1, 0.2]}),
                  lambda: hydrostage.optimize(table1, {path: (0.1, 0.2)}),
                  lambda: hydrostage.monte_carlo(table1, {path: hydrostage.uniform(0.1, 0.2)},
                                                 samples=2)):
        with pytest.raises(RocketError) as e2:
            study()
        assert (e2.value.key, str(e2.value)) == (e.value.key, str(e.value))


BAD = [
    # (where, the bad table, the key the error names)
    ("launcher", {"tube_length": "30 cm"}, "launcher.tube_outer_area"),  # or the diameter
    ("launcher", {**TUBE, "gas_volume": "-5 mL"}, "launcher.gas_volume"),
    ("parachute", {**UPPER_CHUTE, "deploy": "sunrise"}, "stage.2.parachute.deploy"),
    ("parachute", {**UPPER_CHUTE, "deploy": "time"}, "stage.2.parachute.time"),
    ("parachute", {**UPPER_CHUTE, "time": "2 s"}, "stage.2.parachute.time"),
    ("parachute", {**UPPER_CHUTE, "drag_coefficient": -1}, "stage.2.parachute.drag_coefficient"),
    ("parachute", {**UPPER_CHUTE, "delay": "2 L"}, "stage.2.parachute.delay"),
]


@pytest.mark.parametrize("where,table,key", BAD, ids=[f"{k}-{i}" for i, (_, _, k) in enumerate(BAD)])
def test_bad_tables_have_the_cli_message(where, table, key, table1_dict, tmp_path, cli_error):
    d = with_tube_and_chutes(table1_dict)
    launcher, chute = (table, UPPER_CHUTE) if where == "launcher" else (TUBE, table)
    d["launcher"] = launcher
    d["stage"][1]["parachute"] = chute
    with pytest.raises(RocketError) as e:
        hydrostage.Rocket(d)
    assert e.value.key == key, str(e.value)
    # The same rocket as a file: the CLI's message after its "FILE:LINE:COL: " (the dict's
    # "<dict>: ").
    path = tmp_path / "bad.toml"
    path.write_text(table1_toml_with(launcher, LOWER_CHUTE, chute))
    from_cli = cli_error("check", path)
    assert from_cli.startswith(f"{path}:")
    assert str(e.value).startswith("<dict>: ")
    assert str(e.value).split(": ", 1)[1] == from_cli.split(": ", 1)[1]


def table1_toml_with(launcher: dict, lower: dict, upper: dict) -> str:
    """The Table 1 rocket file with a ``[launcher]`` table and each stage's
    ``[stage.parachute]`` (which TOML gives to the ``[[stage]]`` above it)."""

    def table(name: str, t: dict) -> str:
        def value(v):
            return f'"{v}"' if isinstance(v, str) else repr(v)

        return f"[{name}]\n" + "".join(f"{k} = {value(v)}\n" for k, v in t.items()) + "\n"

    text = hydrostage.presets.TABLE1_TOML
    first = text.index("[[stage]]")
    second = text.index("[[stage]]", first + 1)
    valve = text.index("[check_valve]")
    return (text[:first] + table("launcher", launcher) + text[first:second]
            + table("stage.parachute", lower) + text[second:valve]
            + table("stage.parachute", upper) + text[valve:])

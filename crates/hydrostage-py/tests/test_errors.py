"""Every error path: a RocketError (a ValueError) or a FlightError, with the CLI's message."""

from __future__ import annotations

import numpy as np
import pytest

import hydrostage
from hydrostage import FlightError, RocketError
from conftest import EXAMPLES

TABLE1 = EXAMPLES / "chang-weng-table1.toml"
TEXT = TABLE1.read_text()


def test_the_exception_classes():
    assert issubclass(RocketError, ValueError)
    assert issubclass(FlightError, RuntimeError)
    assert RocketError.__module__ == "hydrostage"


BAD_FILES = {
    "syntax": TEXT.replace("[environment]", "[environment"),
    "unknown-key": TEXT.replace("gravity = 9.81", "gravitty = 9.81"),
    "wrong-unit": TEXT.replace('dry_mass = "195 g"', 'dry_mass = "3 L"'),
    "water-over-bottle": TEXT.replace('water_volume = "600 mL"', 'water_volume = "3 L"'),
    "missing-key": TEXT.replace('nozzle_area = 0.00028\n', ""),
    "bad-model": TEXT.replace('model = "chang-weng"', 'model = "newton"'),
    "upper-below-lower": TEXT.replace('pressure = "810400 Pa"          # absolute',
                                      'pressure = "9 atm"'),
}


@pytest.mark.parametrize("case", sorted(BAD_FILES))
def test_bad_rocket_files_have_the_cli_message(case, tmp_path, cli_error):
    text = BAD_FILES[case]
    assert text != TEXT, case
    path = tmp_path / f"{case}.toml"
    path.write_text(text)
    expected = cli_error("check", path)
    with pytest.raises(RocketError) as e:
        hydrostage.Rocket.from_toml(path)
    assert str(e.value) == expected
    assert e.value.file == str(path)
    # The same text given as a string: the same message, named by `source`.
    with pytest.raises(RocketError) as e2:
        hydrostage.Rocket.from_toml(text, source=str(path))
    assert str(e2.value) == expected


def test_error_attributes_name_the_key_and_position(tmp_path):
    path = tmp_path / "r.toml"
    path.write_text(BAD_FILES["wrong-unit"])
    with pytest.raises(RocketError) as e:
        hydrostage.Rocket.from_toml(path)
    err = e.value
    assert err.key == "stage.1.dry_mass"
    before = BAD_FILES["wrong-unit"][: BAD_FILES["wrong-unit"].index('"3 L"')]
    line = before.count("\n") + 1
    column = len(before) - before.rfind("\n")  # 1-based: the value's first character
    assert (err.line, err.column) == (line, column)
    assert str(err).startswith(f"{path}:{line}:{column}: stage.1.dry_mass: ")
    path.write_text(BAD_FILES["syntax"])
    with pytest.raises(RocketError) as e:
        hydrostage.Rocket.from_toml(path)
    assert e.value.key is None and e.value.line is not None


def test_missing_file_is_the_cli_message(cli_error, tmp_path):
    missing = tmp_path / "nope.toml"
    with pytest.raises(RocketError) as e:
        hydrostage.Rocket.from_toml(missing)
    assert str(e.value) == cli_error("check", missing)
    with pytest.raises(RocketError):
        hydrostage.Rocket.from_toml(str(missing))
    with pytest.raises(TypeError):
        hydrostage.Rocket.from_toml(42)


def test_dict_errors_are_the_files_rules(tmp_path, cli_error):
    good = hydrostage.presets.table1().to_dict()
    # The same bad value in a dict and in a file: the same message but for the source name.
    bad = {**good, "stage": [{**good["stage"][0], "pressure": "90 L"}, good["stage"][1]]}
    with pytest.raises(RocketError) as e:
        hydrostage.Rocket(bad)
    assert e.value.key == "stage.1.pressure" and e.value.file == "<dict>"
    path = tmp_path / "r.toml"
    path.write_text(TEXT.replace('pressure = "810400 Pa"          # absolute', 'pressure = "90 L"'))
    from_cli = cli_error("check", path)
    # "<dict>: stage.1.pressure: ..." and "r.toml:LINE:COL: stage.1.pressure: ...".
    assert str(e.value).split(": ", 1)[1] == from_cli.split(": ", 1)[1]
    assert from_cli.startswith(f"{path}:")
    cases = {
        "null": ({**good, "name": None}, "name", "null is not a value"),
        "inf": ({**good, "environment": {**good["environment"], "gravity": float("inf")}},
                "environment.gravity", "expected a finite number"),
        "nan-numpy": ({**good, "environment": {**good["environment"], "gravity": np.float64("nan")}},
                      "environment.gravity", "expected a finite number"),
        "type": ({**good, "environment": {**good["environment"], "gravity": {1, 2}}},
                 "environment.gravity", "a set is not a rocket-file value"),
        "key-type": ({**good, 3: 1}, None, "keys must be strings"),
        "unknown": ({**good, "colour": "red"}, "colour", "unknown key"),
        "empty": ({}, "stage", "missing; expected an array of at least one object, one per stage"),
        "huge-int": ({**good, "simulation": {**good["simulation"], "max_steps": 10**30}},
                     "simulation.max_steps", "too large"),
    }
    for name, (data, key, text) in cases.items():
        with pytest.raises(RocketError) as e:
            hydrostage.Rocket(data)
        assert e.value.key == key, (name, str(e.value))
        assert text in str(e.value), (name, str(e.value))
        assert str(e.value).startswith("<dict>: "), (name, str(e.value))
    with pytest.raises(TypeError, match="Rocket.from_toml"):
        hydrostage.Rocket("stage = 1")


@pytest.mark.parametrize(
    "option,value",
    [("dt", -1.0), ("dt", 2.0), ("t_max", 0.0), ("rtol", 1.0), ("atol", 0.0),
     ("output_interval", -0.5)],
)
def test_invalid_settings_are_the_cli_message(option, value, cli_error):
    # `--dt=-1`: clap takes a bare `-1` for an option.
    expected = cli_error("simulate", TABLE1, f"--{option.replace('_', '-')}={value}")
    rocket = hydrostage.Rocket.from_toml(TABLE1)
    if option in ("rtol", "atol"):
        kwargs = {option: value, "integrator": "dopri5"}
        expected = cli_error("simulate", TABLE1, f"--{option}={value}", "--integrator", "dopri5")
    else:
        kwargs = {option: value}
    with pytest.raises(RocketError) as e:
        hydrostage.simulate(rocket, **kwargs)
    assert str(e.value) == expected
    assert e.value.key == f"simulation.{option}"
    assert e.value.value == value


def test_unknown_model_and_integrator():
    r = hydrostage.presets.table1()
    with pytest.raises(RocketError, match="^model: `newton` is not a model; expected one of chang-weng, refined$"):
        hydrostage.simulate(r, model="newton")
    with pytest.raises(RocketError, match="^integrator: `rk4` is not an integrator"):
        hydrostage.simulate(r, integrator="rk4")


def test_a_flight_over_its_step_limit_is_a_flight_error(tmp_path, cli_error):
    path = tmp_path / "short.toml"
    path.write_text(TEXT.replace("t_max = 60", "t_max = 60\nmax_steps = 20")
                    .replace('integrator = "euler"', 'integrator = "dopri5"'))
    expected = cli_error("simulate", path)
    with pytest.raises(FlightError) as e:
        hydrostage.simulate(hydrostage.Rocket.from_toml(path))
    assert str(e.value) == expected
    assert "max_steps = 20" in str(e.value)
    # The same through the keyword.
    with pytest.raises(FlightError):
        hydrostage.simulate(hydrostage.presets.table1(), integrator="dopri5", max_steps=20)


def test_parameter_paths():
    r = hydrostage.presets.table1()
    with pytest.raises(RocketError) as e:
        r.get("stage.1.colour")
    assert e.value.key == "stage.1.colour" and "is not a stage field" in str(e.value)
    with pytest.raises(RocketError, match="the rocket has 2 of these"):
        r.get("stage.3.dry_mass")
    with pytest.raises(RocketError, match="hold different values"):
        r.get("stage.*.dry_mass")
    with pytest.raises(RocketError) as e:
        r.with_values({"stage.1.water_volume": -1e-4})
    assert str(e.value) == e.value.key + " = -0.0001 is not allowed: expected " + e.value.allowed
    with pytest.raises(RocketError, match="stage.1.bottle_volume"):
        r.with_values({"stage.1.bottle_volume": 0.0005})


def test_study_errors():
    r = hydrostage.presets.table1()
    with pytest.raises(RocketError, match="not a stage field"):
        hydrostage.sweep(r, {"stage.1.colour": [1.0]})
    # A path to a part the rocket lacks, before any flight (not a failed point each).
    with pytest.raises(RocketError, match="the rocket has 2 of these"):
        hydrostage.sweep(r, {"stage.3.water_volume": [1e-4]})
    with pytest.raises(RocketError, match=r"^sweep.stage.1.water_volume = 0 is not allowed: expected at least one value$"):
        hydrostage.sweep(r, {"stage.1.water_volume": []})
    with pytest.raises(RocketError, match="finite values"):
        hydrostage.sweep(r, {"stage.1.water_volume": [0.0005, np.inf]})
    with pytest.raises(RocketError, match="one or two axes, not 3"):
        hydrostage.sweep(r, {"stage.1.water_volume": [1e-4], "stage.2.water_volume": [1e-4],
                             "stage.1.pressure": [8e5]})
    with pytest.raises(RocketError, match="two different paths"):
        hydrostage.sweep(r, {("stage.1.water_volume", "stage.1.water_volume", 9e-4): [5e-4]})
    with pytest.raises(TypeError, match="study variable"):
        hydrostage.sweep(r, {("stage.1.water_volume",): [5e-4]})
    with pytest.raises(TypeError, match="unknown setting 'colour'"):
        hydrostage.sweep(r, {"stage.1.water_volume": [5e-4]}, colour="red")
    # A bad setting is refused before the sweep, as by with_settings.
    with pytest.raises(RocketError, match="^simulation.dt = -1 is not allowed"):
        hydrostage.sweep(r, {"stage.1.water_volume": [5e-4]}, dt=-1.0)

    bounds = {"stage.1.water_volume": (3e-4, 1.2e-3)}
    with pytest.raises(RocketError, match="^figure: `height` is not a figure; expected one of apogee_m"):
        hydrostage.optimize(r, bounds, figure="height")
    with pytest.raises(RocketError, match="^goal: `up` is not a goal"):
        hydrostage.optimize(r, bounds, goal="up")
    with pytest.raises(RocketError, match="optimize.1.upper"):
        hydrostage.optimize(r, {"stage.1.water_volume": (1e-3, 1e-4)})
    with pytest.raises(RocketError, match="optimize.variables"):
        hydrostage.optimize(r, {})
    with pytest.raises(RocketError, match="optimize.max_iterations"):
        hydrostage.optimize(r, bounds, max_iterations=0)
    with pytest.raises(RocketError, match="optimize.x_tolerance"):
        hydrostage.optimize(r, bounds, x_tolerance=2.0)
    # Bounds outside which the rocket is invalid: the optimisation stops with the flight's error.
    with pytest.raises(RocketError, match=r"^the flight failed at \[.*\]: stage.1.water_volume"):
        hydrostage.optimize(r, {"stage.1.water_volume": (1e-4, 5e-3)})

    normal = hydrostage.normal(8.1e5, 1e4)
    with pytest.raises(RocketError, match="monte_carlo.samples"):
        hydrostage.monte_carlo(r, {"stage.*.pressure": normal}, samples=0)
    with pytest.raises(RocketError, match="monte_carlo.chunk_size"):
        hydrostage.monte_carlo(r, {"stage.*.pressure": normal}, samples=5, chunk_size=0)
    with pytest.raises(RocketError, match="monte_carlo.seed"):
        hydrostage.monte_carlo(r, {"stage.*.pressure": normal}, samples=5, seed=-1)
    with pytest.raises(RocketError, match=r"^monte_carlo.stage.\*.pressure.distribution.sd = -1 is not allowed"):
        hydrostage.monte_carlo(r, {"stage.*.pressure": hydrostage.normal(8e5, -1)}, samples=5)
    with pytest.raises(RocketError, match="at least lo"):
        hydrostage.monte_carlo(r, {"stage.*.pressure": hydrostage.uniform(9e5, 8e5)}, samples=5)
    with pytest.raises(RocketError, match="^distribution: `cauchy` is not a distribution"):
        hydrostage.monte_carlo(r, {"stage.*.pressure": ("cauchy", 1.0, 2.0)}, samples=5)
    with pytest.raises(RocketError, match="normal takes 2 numbers"):
        hydrostage.monte_carlo(r, {"stage.*.pressure": ("normal", 1.0)}, samples=5)
    with pytest.raises(TypeError, match="a distribution is"):
        hydrostage.monte_carlo(r, {"stage.*.pressure": 5.0}, samples=5)
    with pytest.raises(RocketError, match="percentile"):
        hydrostage.monte_carlo(r, {"stage.*.pressure": normal}, samples=5,
                               percentile_relative_accuracy=2.0)


def test_simulate_takes_a_rocket_or_a_dict():
    r = hydrostage.presets.table1()
    # A dict is read as Rocket(d).
    assert hydrostage.simulate(r.to_dict()).apogee_m == hydrostage.simulate(r).apogee_m
    for bad in (None, 42, "stage = 1", [r]):
        with pytest.raises(TypeError, match="^simulate: rocket must be a hydrostage.Rocket"):
            hydrostage.simulate(bad)
    with pytest.raises(TypeError, match="^sweep: rocket must be a hydrostage.Rocket"):
        hydrostage.sweep(None, {"stage.1.water_volume": [5e-4]})
    with pytest.raises(RocketError, match="^<dict>: "):
        hydrostage.simulate({"name": "no stages"})


@pytest.mark.parametrize(
    "kwargs,error,match",
    [
        ({"max_steps": -1}, RocketError, r"^simulation.max_steps = -1 is not allowed: expected an integer from 1 to 18446744073709551615$"),
        ({"max_steps": 2**64}, RocketError, r"^simulation.max_steps = 18446744073709551616 is not allowed"),
        ({"max_steps": 1.5}, RocketError, r"^simulation.max_steps = 1.5 is not allowed: expected an integer"),
        ({"max_steps": True}, TypeError, r"^simulation.max_steps must be an integer, not a bool$"),
        ({"max_steps": "10"}, TypeError, r"^simulation.max_steps must be an integer, not str$"),
        ({"dt": 10**400}, RocketError, r"^simulation.dt = an integer of 401 digits is not allowed: expected a finite number$"),
        ({"dt": float("nan")}, RocketError, r"^simulation.dt = nan is not allowed: expected a finite number$"),
        ({"t_max": float("inf")}, RocketError, r"^simulation.t_max = inf is not allowed"),
        ({"dt": True}, TypeError, r"^simulation.dt must be a number, not a bool$"),
        ({"dt": np.bool_(True)}, TypeError, r"^simulation.dt must be a number, not a bool$"),
        ({"dt": "0.001"}, TypeError, r"^simulation.dt must be a number \(int or float\), not str$"),
        ({"rtol": None, "atol": [1e-6]}, TypeError, r"^simulation.atol must be a number"),
        ({"model": 3}, TypeError, r"^model must be a str, not int$"),
    ],
)
def test_settings_arguments_are_checked(kwargs, error, match):
    r = hydrostage.presets.table1()
    with pytest.raises(error, match=match):
        hydrostage.simulate(r, **kwargs)
    with pytest.raises(error, match=match):
        r.with_settings(**kwargs)
    with pytest.raises(error, match=match):
        hydrostage.sweep(r, {"stage.1.water_volume": [5e-4]}, **kwargs)


def test_numpy_numbers_are_numbers():
    r = hydrostage.presets.table1()
    a = hydrostage.simulate(r, dt=np.float64(0.001), max_steps=np.int64(10**6)).apogee_m
    assert a == hydrostage.simulate(r, dt=0.001, max_steps=10**6).apogee_m


def test_with_settings_checks_the_settings_together():
    r = hydrostage.presets.table1()
    with pytest.raises(RocketError) as e:
        r.with_settings(dt=-1)
    assert e.value.key == "simulation.dt" and e.value.value == -1.0
    with pytest.raises(RocketError, match="^simulation.rtol"):
        r.with_settings(integrator="dopri5", rtol=1.0)
    # Euler must fit t_max / dt steps into max_steps.
    with pytest.raises(RocketError, match="^simulation.dt = 0.0005 is not allowed: expected at least t_max / max_steps"):
        r.with_settings(max_steps=10)
    assert r.with_settings(integrator="dopri5", max_steps=10).integrator == "dopri5"


def test_monte_carlo_counts_and_seed_are_checked():
    r = hydrostage.presets.table1()
    normal = hydrostage.normal(8.1e5, 1e4)
    u = {"stage.*.pressure": normal}
    with pytest.raises(RocketError, match=r"^monte_carlo.samples = 18446744073709551616 is not allowed: expected an integer from 1 to 18446744073709551615$"):
        hydrostage.monte_carlo(r, u, samples=2**64)
    with pytest.raises(RocketError, match=r"^monte_carlo.seed = nan is not allowed: expected an integer from 0"):
        hydrostage.monte_carlo(r, u, samples=5, seed=float("nan"))
    with pytest.raises(RocketError, match=r"^monte_carlo.seed = 18446744073709551616 is not allowed"):
        hydrostage.monte_carlo(r, u, samples=5, seed=2**64)
    with pytest.raises(TypeError, match=r"^monte_carlo.seed must be an integer, not a bool$"):
        hydrostage.monte_carlo(r, u, samples=5, seed=True)
    with pytest.raises(RocketError, match=r"^monte_carlo.chunk_size = -3 is not allowed"):
        hydrostage.monte_carlo(r, u, samples=5, chunk_size=-3)
    with pytest.raises(RocketError, match=r"^monte_carlo.percentile_relative_accuracy = nan"):
        hydrostage.monte_carlo(r, u, samples=5, percentile_relative_accuracy=float("nan"))
    with pytest.raises(TypeError, match=r"^normal.sd must be a number, not a bool$"):
        hydrostage.normal(8.1e5, True)
    with pytest.raises(TypeError, match=r"^monte_carlo: uncertain maps each variable"):
        hydrostage.monte_carlo(r, [("stage.*.pressure", normal)], samples=5)
    # The largest seed is accepted.
    assert hydrostage.monte_carlo(r, u, samples=2, seed=2**64 - 1).seed == 2**64 - 1


def test_optimize_bounds_must_be_pairs():
    r = hydrostage.presets.table1()
    for bad in [(3e-4,), (3e-4, 6e-4, 9e-4), 3e-4, "ab"]:
        with pytest.raises(TypeError, match=r"^optimize: the bounds of stage.1.water_volume must be a \(low, high\) pair of numbers"):
            hydrostage.optimize(r, {"stage.1.water_volume": bad})
    with pytest.raises(TypeError, match=r"^optimize.stage.1.water_volume.high must be a number, not a bool$"):
        hydrostage.optimize(r, {"stage.1.water_volume": (3e-4, True)})
    with pytest.raises(RocketError, match=r"^optimize.stage.1.water_volume.low = nan is not allowed"):
        hydrostage.optimize(r, {"stage.1.water_volume": (float("nan"), 6e-4)})
    with pytest.raises(TypeError, match=r"^optimize: bounds maps each variable"):
        hydrostage.optimize(r, [("stage.1.water_volume", (3e-4, 6e-4))])
    with pytest.raises(TypeError, match=r"^optimize.max_iterations must be an integer, not a bool$"):
        hydrostage.optimize(r, {"stage.1.water_volume": (3e-4, 6e-4)}, max_iterations=True)
    with pytest.raises(TypeError, match=r"^sweep: the values of stage.1.water_volume must be numbers"):
        hydrostage.sweep(r, {"stage.1.water_volume": [True, False]})
    with pytest.raises(TypeError, match=r"^stage.1.water_volume must be a number, not a bool$"):
        r.with_values({"stage.1.water_volume": True})


def _nested(depth):
    data = 0.0
    for _ in range(depth):
        data = [data]
    return data


def test_deep_data_is_refused_before_it_is_converted():
    import sys

    from hydrostage import _core

    for depth in (65, 7000):
        with pytest.raises(RocketError, match="nest more than 64 levels deep"):
            _core.Rocket.from_data(_nested(depth), "<dict>")
    # The Python half checks without recursing, whatever the recursion limit.
    limit = sys.getrecursionlimit()
    sys.setrecursionlimit(100_000)
    try:
        with pytest.raises(RocketError, match=r"^<dict>: stage(\.1)+: dicts and lists nest more than 64"):
            hydrostage.Rocket(stage=_nested(7000))
    finally:
        sys.setrecursionlimit(limit)
    cycle: list = []
    cycle.append(cycle)
    with pytest.raises(RocketError, match="nest more than 64 levels deep"):
        hydrostage.Rocket(stage=cycle)
    # 64 levels are read (and refused for what they hold, not for their depth).
    with pytest.raises(RocketError) as e:
        _core.Rocket.from_data(_nested(64), "<dict>")
    assert "levels deep" not in str(e.value)


def test_a_record_too_large_is_refused_before_flying():
    r = hydrostage.presets.table1()
    with pytest.raises(RocketError) as e:
        hydrostage.simulate(r, integrator="dopri5", output_interval=1e-7)
    assert e.value.key == "simulation.output_interval"
    message = str(e.value)
    # 60 s / 1e-7 s per branch, 2 branches.
    assert message.startswith("simulation.output_interval: the flight could record 1.2"), message
    assert "e9 samples (t_max / output_interval = 60 s / 0.0000001 s per branch, 2 branches)" in message
    assert message.endswith("more than the 1.1e7 a flight may keep; raise output_interval or lower t_max")
    # 10**8 steps and the closed-form coasts' samples, 60 s / 0.01 s a branch.
    with pytest.raises(RocketError, match="^simulation.max_steps: the flight could record 1.00012e8 samples"):
        hydrostage.simulate(r, integrator="dopri5", max_steps=10**8)
    with pytest.raises(RocketError, match="^simulation.dt: the flight could record 1.2e8 samples"):
        hydrostage.simulate(r, dt=1e-6, max_steps=10**9)
    # At the limit: a default dopri5 flight (10 million steps allowed) flies.
    assert hydrostage.simulate(r, integrator="dopri5").apogee_m > 0

"""Python's results are the CLI's: the same summary dict, bit for bit, for the same rocket."""

from __future__ import annotations

import pytest

import hydrostage
from conftest import EXAMPLES

ROCKET_FILES = sorted(EXAMPLES.glob("*.toml"))


def test_there_are_example_rockets():
    assert len(ROCKET_FILES) >= 3, ROCKET_FILES


@pytest.mark.parametrize("path", ROCKET_FILES, ids=lambda p: p.name)
def test_summary_is_the_cli_json(path, cli_json):
    flight = hydrostage.simulate(hydrostage.Rocket.from_toml(path))
    assert flight.summary == cli_json(path)


def test_builtin_table1_is_the_cli_default(cli_json):
    # `hydrostage simulate` without a file flies the embedded Table 1 rocket.
    flight = hydrostage.simulate(hydrostage.presets.table1())
    expected = cli_json()
    assert flight.summary == expected
    assert "paper" in flight.summary  # the Table 1 comparison, as the CLI adds it


@pytest.mark.parametrize(
    "options",
    [
        {"model": "refined", "integrator": "dopri5"},
        {"integrator": "dopri5", "rtol": 1e-8, "atol": 1e-9},
        {"dt": 0.001, "t_max": 5.0},
        {"integrator": "dopri5", "output_interval": 0.01},
    ],
    ids=lambda o: ",".join(f"{k}={v}" for k, v in o.items()),
)
def test_overrides_are_the_cli_options(options, cli_json):
    args = []
    for k, v in options.items():
        args += [f"--{k.replace('_', '-')}", str(v)]
    path = EXAMPLES / "chang-weng-table1.toml"
    flight = hydrostage.simulate(hydrostage.Rocket.from_toml(path), **options)
    assert flight.summary == cli_json(path, *args)


def test_text_and_dict_rockets_fly_as_the_file(cli_json):
    path = EXAMPLES / "three-stage.toml"
    from_file = hydrostage.Rocket.from_toml(path)
    from_text = hydrostage.Rocket.from_toml(path.read_text(), source="three-stage.toml")
    from_dict = hydrostage.Rocket(from_file.to_dict())
    assert from_text == from_file == from_dict
    expected = cli_json(path)
    for r in (from_text, from_dict):
        assert hydrostage.simulate(r).summary == expected


def test_to_toml_is_cli_check_output(cli):
    # `hydrostage check` prints the resolved rocket; Rocket.to_toml is the same text.
    path = EXAMPLES / "single-stage.toml"
    out = cli("check", path).stdout
    assert hydrostage.Rocket.from_toml(path).to_toml() in out

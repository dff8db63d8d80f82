"""The test stand from Python: hydrostage.thrust and the thrust records against the CLI.

`thrust(...).to_dict()` and `hydrostage thrust --format json` come from the same library
calls with the same settings, and serde_json writes floats that read back bit for bit, so
they are compared for equality. The synthetic record's figures are worked out by hand (in
its docstring) and hold to 1e-9 relative.
"""

from __future__ import annotations

import json
import os
import pickle
from pathlib import Path

import numpy as np
import pytest

import hydrostage
from conftest import EXAMPLES, REPO

ASEN = EXAMPLES / "asen-2l-test-stand.toml"
LBF = 4.4482216152605  # N, exact by definition


@pytest.fixture(scope="session")
def cli_thrust(cli):
    def run(*args: str) -> dict:
        return json.loads(cli("thrust", *map(str, args), "--format", "json").stdout)

    return run


def burn_integral(t: np.ndarray, f: np.ndarray, a: float, b: float) -> float:
    """The trapezoid integral of the piecewise-linear curve (t, f) from a to b."""
    inside = (t > a) & (t < b)
    tt = np.concatenate(([a], t[inside], [b]))
    ff = np.concatenate(([np.interp(a, t, f)], f[inside], [np.interp(b, t, f)]))
    return float(np.sum((tt[1:] - tt[:-1]) * (ff[1:] + ff[:-1]) / 2))


# ---- the prediction ------------------------------------------------------------------


def test_table1_figures_are_the_cli_json(cli_thrust):
    test = hydrostage.thrust()
    assert test.to_dict() == cli_thrust()
    assert test.model == "refined"  # the thrust command's default, not the rocket's
    for key in ("impulse_n_s", "burn_time_s", "water_phase_s", "air_phase_s", "peak_thrust_n",
                "peak_thrust_20ms_n", "mean_thrust_n", "specific_impulse_s", "water_mass_kg",
                "warnings"):
        assert getattr(test, key) == cli_thrust()[key], key


@pytest.mark.parametrize(
    "python, cli_args",
    [
        ({"rocket": ASEN}, [ASEN]),
        ({"rocket": None, "stage": 2, "threshold_n": 2.0}, ["--stage", 2, "--threshold", 2]),
        ({"model": "chang-weng", "integrator": "euler"},
         ["--model", "chang-weng", "--integrator", "euler"]),
        ({"rocket": ASEN, "integrator": "dopri5", "rtol": 1e-8, "atol": 1e-9},
         [ASEN, "--integrator", "dopri5", "--rtol", 1e-8, "--atol", 1e-9]),
    ],
    ids=["asen", "table1-stage2", "chang-weng-euler", "asen-tight"],
)
def test_options_are_the_cli_options(python, cli_args, cli_thrust):
    assert hydrostage.thrust(**python).to_dict() == cli_thrust(*cli_args)


def test_rocket_as_file_text_dict_or_rocket_fly_alike():
    r = hydrostage.Rocket.from_toml(ASEN)
    expected = hydrostage.thrust(ASEN).to_dict()
    for given in (str(ASEN), ASEN.read_text(), r, r.to_dict()):
        assert hydrostage.thrust(given).to_dict() == expected


def test_the_curve_holds_the_figures():
    rocket = hydrostage.presets.table1()
    test = hydrostage.thrust(rocket)
    t, f = test.time_s, test.thrust_n
    assert t.shape == f.shape and t.size > 100 and not t.flags.writeable
    start, end = test.start_s, test.start_s + test.burn_time_s
    # The burn lies within the curve: it starts at the threshold, or at the release when
    # the thrust starts above it (the models' jet starts at full pressure), and it ends at
    # the threshold.
    assert t[0] <= start < end <= t[-1]
    if start == t[0]:
        assert f[0] >= test.threshold_n
    else:
        assert np.interp(start, t, f) == pytest.approx(test.threshold_n, rel=1e-9)
    assert np.interp(end, t, f) == pytest.approx(test.threshold_n, rel=1e-9)
    # Impulse = the trapezoid integral of the arrays over the burn; mean = impulse / time.
    assert burn_integral(t, f, start, end) == pytest.approx(test.impulse_n_s, rel=1e-9)
    assert test.mean_thrust_n == pytest.approx(test.impulse_n_s / test.burn_time_s, rel=1e-12)
    assert test.peak_thrust_n == f.max()
    # The water is the rocket's, and the specific impulse its impulse per weight at g0.
    water = rocket.get("stage.1.water_volume") * rocket.get("environment.water_density")
    assert test.water_mass_kg == pytest.approx(water, rel=1e-12)
    assert test.specific_impulse_s == pytest.approx(
        test.impulse_n_s / (water * 9.80665), rel=1e-12
    )
    assert test.measured == []
    assert "measured" not in test.to_dict()


def test_bad_stage_and_threshold_are_the_cli_errors(cli_error):
    with pytest.raises(hydrostage.RocketError) as e:
        hydrostage.thrust(stage=3)
    assert e.value.key == "stage"
    assert str(e.value) == cli_error("thrust", "--stage", "3")
    with pytest.raises(hydrostage.RocketError) as e:
        hydrostage.thrust(threshold_n=1e6)
    assert e.value.key == "threshold_n"
    assert str(e.value) == cli_error("thrust", "--threshold", "1000000")
    with pytest.raises(TypeError, match="unknown setting 'dtt'"):
        hydrostage.thrust(dtt=0.1)
    with pytest.raises(TypeError, match="baseline"):
        hydrostage.thrust(baseline=1)
    with pytest.raises(hydrostage.RocketError, match="baseline"):
        hydrostage.thrust(baseline="quadratic")
    with pytest.raises(hydrostage.RocketError, match="high_pass"):
        hydrostage.thrust(high_pass="auto")


# ---- a record from a CSV file ----------------------------------------------------------


def write_pulse(path: Path) -> Path:
    """A CSV record in ms and lbf, a sample every ms from 0 to 2500 ms (room for the
    post-burn window, 1-2 s after the start): 3 N everywhere (the zero), plus 80 N from 400 to 600 ms with 1 ms ramps. Zeroed, the 5 N threshold is crossed
    1/16 of the way up each ramp, so the burn lasts 200 + 2 × 15/16 ms = 201.875 ms and holds
    16 N s plus 2 × 80 N × 1 ms × (1 − 1/16²)/2: 16.0796875 N s; its 20 ms peak is 80 N."""
    lines = ["time_ms,thrust_lbf,comment_column"]
    for i in range(2501):
        f = 3.0 + (80.0 if 400 <= i <= 600 else 0.0)
        lines.append(f"{i},{f / LBF!r},x")
    path.write_text("\n".join(lines) + "\n")
    return path


def test_record_read_from_a_csv_file(tmp_path):
    path = write_pulse(tmp_path / "pulse.csv")
    r = hydrostage.read_thrust_record(path)
    assert (r.name, len(r)) == ("pulse.csv", 2501)
    assert (r.sample_rate_hz, r.water_mass_kg, r.gauge_pressure_pa) == (None, None, None)
    assert np.allclose(r.time_s, np.arange(2501) / 1000.0, rtol=0, atol=1e-15)
    assert r.thrust_n[0] == pytest.approx(3.0, rel=1e-12)
    assert r.thrust_n[500] == pytest.approx(83.0, rel=1e-12)
    assert not r.thrust_n.flags.writeable
    assert hydrostage.read_thrust_record(str(path), name="mine").name == "mine"
    assert hydrostage.read_thrust_record(path.read_text()).name == "<string>"
    assert hydrostage.read_thrust_record(path.read_text()).thrust_n.tolist() == r.thrust_n.tolist()

    p = r.process()
    assert p.zero_n == pytest.approx(3.0, rel=1e-12)
    assert p.zero_window_s == (0.0, 0.25)
    assert p.noise_n < 1e-12
    assert p.start_s == pytest.approx(0.3990625, rel=1e-9)
    m = p.metrics
    assert m.impulse_n_s == pytest.approx(16.0796875, rel=1e-9)
    assert m.burn_time_s == pytest.approx(0.201875, rel=1e-9)
    assert m.peak_thrust_20ms_n == pytest.approx(80.0, rel=1e-9)
    assert m.mean_thrust_n == pytest.approx(16.0796875 / 0.201875, rel=1e-9)
    assert (p.baseline, p.high_pass_time_constant_s, p.post_burn_level_n) == ("none", None, None)
    # A constant baseline of a record that comes back to its zero takes nothing off.
    c = r.process(baseline="constant")
    assert c.post_burn_level_n == pytest.approx(0.0, abs=1e-12)
    assert c.metrics.impulse_n_s == pytest.approx(16.0796875, rel=1e-9)


def test_record_beside_the_prediction_is_the_cli_measured(tmp_path, cli_thrust):
    path = write_pulse(tmp_path / "pulse.csv")
    test = hydrostage.thrust(ASEN, measured=[path])
    assert test.to_dict() == cli_thrust(ASEN, "--measured", path)
    (m,) = test.measured
    assert m.name == "pulse.csv"
    assert m.impulse_n_s == pytest.approx(16.0796875, rel=1e-9)
    assert m.rms_error_n > 0
    # The record's own processing is the one beside the prediction.
    alone = hydrostage.read_thrust_record(path).process()
    assert m.metrics == alone.metrics
    assert np.array_equal(m.processed.thrust_n, alone.thrust_n)
    # Aligned: its burn starts, at the threshold, where the prediction's does.
    assert np.interp(test.start_s, m.time_s, m.thrust_n) == pytest.approx(5.0, rel=1e-9)
    assert np.array_equal(m.time_s - test.start_s, alone.time_s - alone.metrics.start_s)


def test_record_from_arrays_processes_and_pickles():
    t = np.arange(1001) / 1000.0
    f = np.where((t >= 0.4) & (t <= 0.6), 80.0, 0.0) + 3.0
    r = hydrostage.ThrustRecord.from_arrays(t, f, name="pulse", sample_rate_hz=1000.0)
    assert r.process().metrics.impulse_n_s == pytest.approx(16.0796875, rel=1e-9)
    back = pickle.loads(pickle.dumps(r))
    assert back == r and back.sample_rate_hz == 1000.0
    with pytest.raises(hydrostage.RocketError) as e:
        hydrostage.ThrustRecord.from_arrays(t[::-1], f)
    assert e.value.key == "thrust_record.time_s[1]"


# ---- broken records --------------------------------------------------------------------


def test_a_bad_number_names_its_line_as_the_cli_does(tmp_path, cli_error):
    path = tmp_path / "broken.csv"
    path.write_text("time_s,thrust_n\n0,1\n0.001,x\n")
    with pytest.raises(hydrostage.RocketError) as e:
        hydrostage.read_thrust_record(path)
    assert (e.value.file, e.value.line, e.value.key) == ("broken.csv", 3, "thrust_n")
    assert str(e.value).startswith("broken.csv:3: thrust_n: `x` is not a number")
    assert str(e.value) == cli_error("thrust", "--measured", str(path))
    with pytest.raises(hydrostage.RocketError) as e:
        hydrostage.thrust(measured=[path])
    assert e.value.line == 3


@pytest.mark.parametrize(
    "text, line, words",
    [
        ("", None, "empty"),
        ("time_s,force_n\n0,1\n0.001,2\n", 1, "thrust"),
        ("time_s,thrust_n\n0,1\n0.001\n", 3, ""),
        ("time_s,thrust_furlong\n0,1\n", 1, "furlong"),
    ],
    ids=["empty", "no-thrust-column", "short-line", "unknown-unit"],
)
def test_broken_text_is_refused_with_its_line(text, line, words):
    with pytest.raises(hydrostage.RocketError) as e:
        hydrostage.read_thrust_record(text + "\n", name="bad.csv")
    assert e.value.file == "bad.csv"
    assert e.value.line == line
    assert str(e.value).startswith("bad.csv" + (f":{line}:" if line else ":"))
    assert words in str(e.value)


def test_a_record_too_short_or_never_started_names_the_record():
    with pytest.raises(hydrostage.RocketError, match="thrust_record.time_s"):
        hydrostage.read_thrust_record("time_s,thrust_n\n0,1\n0.1,2\n", name="short.csv")
    t = np.arange(1001) / 1000.0
    quiet = hydrostage.ThrustRecord.from_arrays(t, np.zeros_like(t), name="quiet")
    with pytest.raises(hydrostage.RocketError) as e:
        quiet.process()
    assert str(e.value).startswith("quiet: ")
    assert e.value.key == "processing.start_threshold_n"


# ---- the ASEN fixtures -----------------------------------------------------------------


def fixtures() -> Path:
    """`$HYDROSTAGE_VALIDATION_DIR/asen-static` (or that folder itself when it holds the
    fixtures), else `../shared/validation/asen-static` beside the repository, as the Rust
    tests find it; skips with a message when it is missing."""
    given = os.environ.get("HYDROSTAGE_VALIDATION_DIR")
    if given and (Path(given) / "2016-la-tests").is_dir():
        d = Path(given)
    elif given:
        d = Path(given) / "asen-static"
    else:
        d = REPO.parent / "shared" / "validation" / "asen-static"
    if not d.is_dir():
        pytest.skip(f"no fixtures at {d} (set HYDROSTAGE_VALIDATION_DIR to the validation folder)")
    return d


def test_every_fixture_reads():
    d = fixtures()
    files = sorted(d.glob("20*/*.txt"))
    assert len(files) == 22, files
    for path in files:
        r = hydrostage.read_thrust_record(path)
        assert r.name == path.name
        assert r.sample_rate_hz == 1652.0, path.name
        assert r.time_s[1] == pytest.approx(1 / 1652.0, rel=1e-12)
        # Water and pressure as the headers give them: about 1000 g at 40 psi, or both blank
        # (two 2020 files).
        if r.water_mass_kg is None:
            assert r.gauge_pressure_pa is None, path.name
        else:
            assert 0.996 <= r.water_mass_kg <= 1.004, path.name
            assert r.gauge_pressure_pa == pytest.approx(40 * 6894.757293168, rel=1e-12), path.name


@pytest.mark.parametrize(
    "folder, options, cli_options",
    [
        ("2020-la-demo", {"baseline": "linear"}, ["--baseline", "linear"]),
        ("2016-la-tests", {"baseline": "linear", "high_pass": "fit"},
         ["--baseline", "linear", "--high-pass", "fit"]),
        ("2016-la-tests", {"high_pass": 0.3, "moving_average_s": 0.01, "zero_window_s": 0.2},
         ["--high-pass", "0.3", "--moving-average", "0.01", "--zero-window", "0.2"]),
    ],
    ids=["2020-linear", "2016-fit-linear", "2016-given"],
)
def test_fixtures_beside_the_prediction_are_the_cli_measured(folder, options, cli_options,
                                                             cli_thrust):
    files = sorted((fixtures() / folder).glob("*.txt"))
    test = hydrostage.thrust(ASEN, measured=files, **options)
    expected = cli_thrust(ASEN, "--measured", *files, *cli_options)
    assert test.to_dict() == expected
    assert [m.name for m in test.measured] == [p.name for p in files]
    for m, e in zip(test.measured, expected["measured"]):
        assert m.impulse_n_s == e["impulse_n_s"]
        assert m.rms_error_n == e["rms_error_n"]
        tau = m.processed.high_pass_time_constant_s
        assert (tau is None) == ("high_pass" not in options)

"""Issue 16 from Python: the branches' position and velocity in three dimensions, the summary's
landing points and rail exit, and the launcher's and wind's keys, each as the CLI gives them."""

from __future__ import annotations

import numpy as np
import pytest

import hydrostage

#: The arrays of a branch's position and velocity: x east, y north of the pad, z up.
XYZ = ["x_m", "y_m", "z_m", "vx_m_s", "vy_m_s", "vz_m_s"]
#: A branch's landing figures in the summary.
LANDING = ["landing_x_m", "landing_y_m", "range_m", "bearing_deg"]



@pytest.fixture(scope="module")
def table1_flight():
    return hydrostage.simulate(hydrostage.presets.table1())


def test_every_branch_carries_its_position_and_velocity_in_three_dimensions(table1_flight):
    for name, b in table1_flight.branches.items():
        n = len(b)
        for key in XYZ:
            a = getattr(b, key)
            assert isinstance(a, np.ndarray) and a.shape == (n,) and a.dtype == np.float64, (name, key)
            assert not a.flags.writeable, (name, key)
            assert np.all(np.isfinite(a)), (name, key)
        # Table 1 flies straight up in still air: nothing moves east or north, and z and vz
        # are the height and the upward velocity.
        for key in ["x_m", "y_m", "vx_m_s", "vy_m_s"]:
            assert np.all(getattr(b, key) == 0.0), (name, key)
        assert np.array_equal(b.z_m, b.height_m), name
        assert np.array_equal(b.vz_m_s, b.velocity_m_s), name
    df = table1_flight.to_pandas()
    for key in XYZ:
        assert key in df.columns, key
    main = df[df.branch == "main"]
    assert np.array_equal(main.z_m.to_numpy(), table1_flight.branches["main"].height_m)


def test_the_summary_says_where_each_branch_landed_and_how_it_left_the_rail(table1_flight, cli_json):
    s = table1_flight.summary
    # No rail on Table 1's bare pad.
    assert "rail_exit_speed_m_s" in s and s["rail_exit_speed_m_s"] is None
    for b in s["branches"]:
        assert b["landed"], b
        # Straight up, straight down: on the pad, range 0, bearing 0 by convention.
        assert [b[k] for k in LANDING] == [0.0, 0.0, 0.0, 0.0], b
    for e in table1_flight.events:
        assert (e["x_m"], e["y_m"]) == (0.0, 0.0), e
        assert e["speed_m_s"] == abs(e["velocity_m_s"]), e
    # As the CLI prints it, key for key.
    assert s == cli_json()


def test_a_branch_that_did_not_land_has_no_landing_point():
    f = hydrostage.simulate(hydrostage.presets.table1(), t_max=1.0)
    for b in f.summary["branches"]:
        assert not b["landed"], b
        assert [b[k] for k in LANDING + ["landing_speed_m_s"]] == [None] * 5, b


def test_a_launch_at_45_degrees_to_the_east_lands_east_of_the_pad():
    base = hydrostage.presets.table1().to_dict()
    f = hydrostage.simulate(dict(base, launcher={"elevation": "45 deg", "azimuth": "90 deg"}))
    main = f.summary["branches"][0]
    x, y, range_m = main["landing_x_m"], main["landing_y_m"], main["range_m"]
    assert x > 0 and abs(y) < 1e-6 * range_m, main
    assert main["bearing_deg"] == pytest.approx(90.0, abs=1e-6)
    b = f.branches["main"]
    assert b.x_m[-1] == x and b.y_m[-1] == y
    assert np.all(b.x_m >= 0.0)


def test_the_launcher_and_wind_keys_are_the_rocket_files(tmp_path):
    base = hydrostage.presets.table1().to_dict()
    launcher = {"elevation": "80 deg", "azimuth": 90, "rail_length": "0.5 m", "pad_height": 0.25}
    wind = {"speed": "10 km/h", "direction": "270 deg", "reference_height": "10 m",
            "profile": "power", "exponent": 0.143}
    environment = dict(base.get("environment", {}), wind=wind)
    from_keywords = hydrostage.Rocket(base, launcher=launcher, environment=environment)
    text = (
        hydrostage.presets.TABLE1_TOML
        + '\n[launcher]\nelevation = "80 deg"\nazimuth = 90\nrail_length = "0.5 m"\npad_height = 0.25\n'
        + '\n[environment.wind]\nspeed = "10 km/h"\ndirection = "270 deg"\nreference_height = "10 m"\n'
        + 'profile = "power"\nexponent = 0.143\n'
    )
    assert hydrostage.Rocket.from_toml(text) == from_keywords
    assert hydrostage.Rocket(from_keywords.to_dict()) == from_keywords
    # A bad value names its key, as the file's reader does.
    with pytest.raises(hydrostage.RocketError) as e:
        hydrostage.Rocket(base, launcher={"elevation": "120 deg"})
    assert e.value.key == "launcher.elevation"

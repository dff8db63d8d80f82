"""Sharded studies from Python: ``shard=(K, N)`` and ``hydrostage.merge``, bit for bit equal
to the study run whole (every field compared exactly, floats by their bits), over a Dask
cluster too; bad shards and parts of other studies refused with messages that say why."""

from __future__ import annotations

import dataclasses
import math
import pickle
import struct

import numpy as np
import pytest

import hydrostage


@pytest.fixture(scope="module")
def rocket():
    return hydrostage.presets.table1().with_settings(integrator="dopri5")


GRID = {
    "stage.1.water_volume": [4e-4, 6e-4, 5e-3],  # 5 L does not fit: a failed row each
    "check_valve.pressure_difference": [2e5, 3e5, 3.5e5, 4e5],
}


def inputs():
    # Second-stage water so uncertain that some draws are negative (failed samples).
    return {
        "stage.*.pressure": hydrostage.normal(810400, 20000),
        ("stage.2.water_volume", "stage.1.water_volume", 0.00072): hydrostage.normal(
            0.00012, 0.00012
        ),
    }


def bits(x):
    """Floats by their bits (NaN included), arrays by their bytes, the rest as they are."""
    if isinstance(x, float):
        return ("f", struct.pack("<d", x))
    if isinstance(x, np.ndarray):
        return ("a", x.dtype.str, x.shape, x.tobytes())
    if isinstance(x, dict):
        return {k: bits(v) for k, v in x.items()}
    if isinstance(x, (list, tuple)):
        return [bits(v) for v in x]
    return x


def assert_same(a, b):
    assert type(a) is type(b)
    for f in dataclasses.fields(a):
        assert bits(getattr(a, f.name)) == bits(getattr(b, f.name)), f.name


def test_a_sweep_in_three_shards_merges_into_the_whole_sweep_bit_for_bit(rocket):
    whole = hydrostage.sweep(rocket, GRID)
    assert whole.shard is None and whole.indices is None and len(whole.errors) == 4
    parts = [hydrostage.sweep(rocket, GRID, shard=(k, 3)) for k in (1, 2, 3)]
    assert parts[1].shard == (2, 3) and list(parts[1].indices) == [4, 5, 6, 7]
    assert parts[1].apogee_m.shape == (4,) and parts[1].values.shape == (4, 2)
    assert parts[1].shape == (3, 4)
    # "K/N" works as well as (K, N), and a shard pickles (to travel to a worker and back).
    assert_same(pickle.loads(pickle.dumps(hydrostage.sweep(rocket, GRID, shard="2/3"))), parts[1])
    assert_same(hydrostage.merge([parts[2], parts[0], parts[1]]), whole)
    # The best point of a shard is named by its index in the whole sweep.
    index, value = parts[1].best()
    assert whole.apogee_m[index] == value


def test_a_monte_carlo_in_three_shards_merges_into_the_whole_run_bit_for_bit(rocket):
    whole = hydrostage.monte_carlo(rocket, inputs(), samples=301, seed=11)
    assert whole.failures > 20 and whole.partial is None
    parts = [hydrostage.monte_carlo(rocket, inputs(), samples=301, seed=11, shard=(k, 3))
             for k in (1, 2, 3)]
    assert [p.samples for p in parts] == [100, 100, 101]
    assert list(parts[2].indices) == list(range(200, 301))
    assert np.array_equal(parts[2].values, whole.values[200:])
    assert all(p.failures > 0 for p in parts)
    assert parts[0].stats["apogee_m"]["mean"] != whole.stats["apogee_m"]["mean"]
    parts = [pickle.loads(pickle.dumps(p)) for p in parts]
    assert_same(hydrostage.merge([parts[1], parts[2], parts[0]]), whole)
    # Without the samples kept, the statistics merge the same.
    lean = [hydrostage.monte_carlo(rocket, inputs(), samples=301, seed=11, shard=(k, 3),
                                   keep_samples=False) for k in (1, 2, 3)]
    merged = hydrostage.merge(lean)
    assert bits(merged.stats) == bits(whole.stats) and merged.values is None


def test_bad_shards_are_refused_saying_what_is_wrong(rocket):
    for shard, problem in [
        ((0, 3), "K = 0: shards are counted from 1"),
        ((4, 3), "K = 4 is more than N = 3"),
        ((1, 0), "N = 0: a study is cut into at least 1 shard"),
        ("3/x", 'N = "x" is not a whole number'),
        ((-1, 3), 'K = "-1" is not a whole number'),
    ]:
        with pytest.raises(hydrostage.RocketError) as e:
            hydrostage.sweep(rocket, GRID, shard=shard)
        assert str(e.value).startswith(f'shard "{shard if isinstance(shard, str) else "%d/%d" % shard}": {problem}; expected K/N')
        assert e.value.key == "shard"
        with pytest.raises(hydrostage.RocketError, match="shards are counted from 1"):
            hydrostage.monte_carlo(rocket, inputs(), samples=10, shard=(0, 3))
    with pytest.raises(TypeError, match="shard is"):
        hydrostage.sweep(rocket, GRID, shard=(1.0, 3))


def test_merge_refuses_parts_that_are_not_every_shard_of_one_study(rocket):
    mc = lambda k, n=3, seed=1, r=rocket, **kw: hydrostage.monte_carlo(  # noqa: E731
        r, inputs(), samples=30, seed=seed, shard=(k, n), **kw)
    a, b, c = mc(1), mc(2), mc(3)

    def refused(parts, text):
        with pytest.raises(hydrostage.RocketError) as e:
            hydrostage.merge(parts)
        assert text in str(e.value), str(e.value)
        assert e.value.key == "parts"

    refused([a, c], "missing shard: 2/3; a merge needs every shard 1/3 to 3/3 once")
    refused([a, b, b, c], "shard 2/3 is given twice: parts[1] and parts[2]")
    refused([a, mc(2, n=4), c], "the number of shards N 4 (shard 2/4) in parts[1]")
    refused([a, b, mc(3, seed=2)], "parts[2] and parts[0] are parts of different studies: seed 2")
    refused([a, b, mc(3, r=rocket.with_settings(dt=0.001))],
            "parts[2] and parts[0] are parts of different studies: their rockets differ")
    other = hydrostage.monte_carlo(rocket, {"stage.*.pressure": hydrostage.normal(810400, 1)},
                                   samples=30, seed=1, shard=(3, 3))
    refused([a, b, other], "their inputs differ")
    refused([a, b, hydrostage.monte_carlo(rocket, inputs(), samples=30, seed=1)],
            "parts[2] is a whole Monte Carlo, not a shard's result")
    refused([a, b, mc(3, keep_samples=False)], "all or none")
    s = [hydrostage.sweep(rocket, GRID, shard=(k, 2)) for k in (1, 2)]
    refused([s[0], hydrostage.sweep(rocket, {"stage.1.water_volume": [4e-4] * 12}, shard=(2, 2))],
            "their parameters differ")
    with pytest.raises(TypeError, match="SweepResult"):
        hydrostage.merge([s[0], a])
    with pytest.raises(hydrostage.RocketError, match="nothing to merge"):
        hydrostage.merge([])


def _table1_monte_carlo(shard, samples: int, seed: int):
    """What a Dask worker runs: one shard, from the rocket's preset (nothing shared)."""
    rocket = hydrostage.presets.table1().with_settings(integrator="dopri5")
    return hydrostage.monte_carlo(rocket, inputs(), samples=samples, seed=seed, shard=shard)


def test_a_monte_carlo_over_a_dask_cluster_merges_into_the_whole_run_bit_for_bit():
    distributed = pytest.importorskip(
        "dask.distributed", reason="dask.distributed is not installed (pip install distributed)"
    )
    # Threads, not processes: the flights release the GIL, and worker processes would only
    # add their start-up here (examples/dask_montecarlo.py runs them in processes).
    with distributed.LocalCluster(n_workers=2, threads_per_worker=1, processes=False,
                                  dashboard_address=None) as cluster, \
            distributed.Client(cluster) as client:
        futures = [client.submit(_table1_monte_carlo, (k, 5), 500, 3, pure=False)
                   for k in range(1, 6)]
        parts = client.gather(futures)
    assert sorted(p.shard for p in parts) == [(k, 5) for k in range(1, 6)]
    merged = hydrostage.merge(parts)
    assert_same(merged, _table1_monte_carlo(None, 500, 3))
    assert merged.samples == 500 and math.isfinite(merged.stats["apogee_m"]["std"])

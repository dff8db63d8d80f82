"""A Monte Carlo of the Table 1 rocket run over a Dask cluster in shards, merged, and checked
against the same run flown whole: equal bit for bit.

    pip install "./crates/hydrostage-py[dask]"
    python crates/hydrostage-py/examples/dask_montecarlo.py [--samples N] [--shards K]
        [--workers W] [--threads]

Each shard ``hydrostage.monte_carlo(..., shard=(k, K))`` flies its block of the sample
indices, each sample drawn from the seed and its index alone, and comes back (pickled) with
the exact accumulators of its statistics; ``hydrostage.merge`` combines them into what the
whole run gives. A LocalCluster of worker processes stands in for a real cluster: give
``Client`` your scheduler's address instead (``Client("tcp://scheduler:8786")``); every
worker needs the hydrostage package. ``--threads`` runs the workers as threads of this
process (the flights release the GIL).
"""

from __future__ import annotations

import argparse
import dataclasses
import struct
import sys
import time

import numpy as np
from dask.distributed import Client, LocalCluster

import hydrostage

PSI = 6894.757293168  # Pa
ATM = 101325.0  # Pa


def inputs() -> dict:
    """The spreads of a hand-filled launch, in SI: the [uncertainty] table of
    examples/chang-weng-table1-uncertainty.toml (whose comments justify each)."""
    return {
        "stage.*.pressure": hydrostage.normal(810400, 2 * PSI),
        "stage.1.water_volume": hydrostage.normal(600e-6, 8e-6),
        "stage.2.water_volume": hydrostage.normal(120e-6, 3e-6),
        "stage.1.dry_mass": hydrostage.normal(0.195, 0.001),
        "stage.2.dry_mass": hydrostage.normal(0.174, 0.001),
        "check_valve.pressure_difference": hydrostage.truncated_normal(
            3.75 * ATM, 0.1 * ATM, 3.35 * ATM, 4.15 * ATM
        ),
    }


def run(shard, samples: int, seed: int) -> hydrostage.MonteCarloResult:
    """One shard (or, with None, the whole run): what each worker does, from nothing but
    its arguments."""
    rocket = hydrostage.presets.table1().with_settings(integrator="dopri5")
    return hydrostage.monte_carlo(
        rocket, inputs(), samples=samples, seed=seed, shard=shard, keep_samples=False
    )


def bits(x):
    """Floats by their bits (NaN included), arrays by their bytes, the rest as they are."""
    if isinstance(x, float):
        return struct.pack("<d", x)
    if isinstance(x, np.ndarray):
        return (x.dtype.str, x.shape, x.tobytes())
    if isinstance(x, dict):
        return {k: bits(v) for k, v in x.items()}
    if isinstance(x, (list, tuple)):
        return [bits(v) for v in x]
    return x


def differences(a, b) -> list:
    """The fields in which two results differ, bit for bit."""
    return [f.name for f in dataclasses.fields(a) if bits(getattr(a, f.name)) != bits(getattr(b, f.name))]


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--samples", type=int, default=20000)
    ap.add_argument("--seed", type=int, default=1)
    ap.add_argument("--shards", type=int, default=8, help="shards (more than workers balances)")
    ap.add_argument("--workers", type=int, default=2)
    ap.add_argument("--threads", action="store_true", help="thread workers, not processes")
    args = ap.parse_args()

    with LocalCluster(
        n_workers=args.workers,
        threads_per_worker=1,
        processes=not args.threads,
        dashboard_address=None,
    ) as cluster, Client(cluster) as client:
        start = time.perf_counter()
        futures = [
            client.submit(run, (k, args.shards), args.samples, args.seed, pure=False)
            for k in range(1, args.shards + 1)
        ]
        parts = client.gather(futures)
        sharded_s = time.perf_counter() - start
    merged = hydrostage.merge(parts)

    start = time.perf_counter()
    whole = run(None, args.samples, args.seed)
    whole_s = time.perf_counter() - start

    a = merged.stats["apogee_m"]
    print(
        f"{args.samples} flights in {args.shards} shards on {args.workers} "
        f"{'thread' if args.threads else 'process'} workers: {sharded_s:.2f} s "
        f"(whole, in this process: {whole_s:.2f} s)"
    )
    print(
        f"apogee {a['mean']:.3f} ± {a['std']:.3f} m, 5-95 %: {a['p5']:.2f}-{a['p95']:.2f} m; "
        f"{merged.failures} failed"
    )
    diff = differences(merged, whole)
    if diff:
        print(f"the merge differs from the whole run in: {', '.join(diff)}", file=sys.stderr)
        return 1
    print("merged shards == whole run, bit for bit")
    return 0


if __name__ == "__main__":
    sys.exit(main())

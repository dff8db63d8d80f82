"""Long calls release the GIL, and Ctrl-C interrupts them."""

from __future__ import annotations

import os
import signal
import subprocess
import sys
import textwrap
import threading

import numpy as np
import pytest

import hydrostage


def test_a_sweep_in_a_thread_lets_python_run():
    rocket = hydrostage.presets.table1()
    started = threading.Event()
    result = {}

    def work():
        started.set()
        result["sweep"] = hydrostage.sweep(
            rocket, {"stage.1.water_volume": np.linspace(0.0003, 0.0012, 300)}
        )

    t = threading.Thread(target=work)
    t.start()
    started.wait()
    # While the sweep runs, this thread keeps executing Python bytecode. If the sweep held
    # the GIL, this loop could not run until it returned (Rust code is never preempted by
    # the interpreter's switch interval), so `while_running` would stay near 0.
    while_running = 0
    while t.is_alive():
        while_running += 1
    t.join()
    s = result["sweep"]
    assert s.ok.all() and s.shape == (300,)
    # 300 flights take a good fraction of a second on any machine; a free main thread runs
    # this loop hundreds of thousands of times in that time.
    assert while_running > 10_000, while_running


def test_threads_run_studies_in_parallel_with_the_same_results():
    rocket = hydrostage.presets.table1()
    values = np.linspace(0.0004, 0.001, 40)
    results = [None] * 3

    def work(i):
        results[i] = hydrostage.sweep(rocket, {"stage.1.water_volume": values})

    threads = [threading.Thread(target=work, args=(i,)) for i in range(3)]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    for r in results[1:]:
        assert np.array_equal(r.apogee_m, results[0].apogee_m)


INTERRUPT = textwrap.dedent(
    """
    import signal, sys, numpy as np, hydrostage
    # Python leaves SIGINT ignored if it started ignored, as it does under a shell that ran
    # the tests in the background without job control: Ctrl-C must reach the study.
    signal.signal(signal.SIGINT, signal.default_int_handler)
    r = hydrostage.presets.table1()
    study = sys.argv[1]
    print("started", flush=True)
    try:
        if study == "sweep":
            # About 10^5 flights: many minutes on two cores.
            hydrostage.sweep(r, {"stage.1.water_volume": np.linspace(3e-4, 1.2e-3, 100_000)})
        elif study == "monte_carlo":
            hydrostage.monte_carlo(r, {"stage.*.pressure": hydrostage.normal(810400, 5000)},
                                   samples=10_000_000, keep_samples=False)
        elif study == "optimize":
            # Five variables at a fine step: about 1 800 flights of some 50 ms each.
            hydrostage.optimize(r, {"stage.1.water_volume": (4e-4, 1.1e-3),
                                    "stage.2.water_volume": (5e-5, 4e-4),
                                    "stage.1.dry_mass": (0.1, 0.3),
                                    "stage.2.dry_mass": (0.1, 0.3),
                                    "check_valve.pressure_difference": (2e5, 5e5)},
                                max_iterations=10**6, f_tolerance=1e-15, dt=2e-5)
    except KeyboardInterrupt:
        print("interrupted", flush=True)
        sys.exit(3)
    print("finished", flush=True)
    """
)


@pytest.mark.parametrize("study", ["sweep", "monte_carlo", "optimize"])
def test_ctrl_c_interrupts_a_long_study(study):
    if sys.platform == "win32":  # pragma: no cover
        pytest.skip("SIGINT to a child process is POSIX")
    p = subprocess.Popen(
        [sys.executable, "-c", INTERRUPT, study],
        stdout=subprocess.PIPE,
        stderr=subprocess.PIPE,
        text=True,
    )
    try:
        assert p.stdout.readline().strip() == "started"
        # Give it time to be inside the Rust call, then press Ctrl-C.
        try:
            p.wait(timeout=1.0)
        except subprocess.TimeoutExpired:
            pass
        assert p.poll() is None, "the study ended before it was interrupted"
        os.kill(p.pid, signal.SIGINT)
        # Without the interrupt the study runs for many minutes: a bound, not a speed test.
        out, err = p.communicate(timeout=120)
    finally:
        if p.poll() is None:
            p.kill()
            p.communicate()
    assert p.returncode == 3, (out, err)
    assert out.strip() == "interrupted", (out, err)

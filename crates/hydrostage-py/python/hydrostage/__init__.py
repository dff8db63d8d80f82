"""hydrostage: water-rocket flights with check-valve staging (Chang & Weng), from Python.

The physics is the Rust library ``hydrostage``; this package is a thin layer over it.
Everything is SI (m, kg, s, Pa, m², m³, K) and every name carries its unit
(``apogee_m``, ``pressure_pa``), as in the CLI's output.

>>> import hydrostage
>>> rocket = hydrostage.presets.table1()
>>> flight = hydrostage.simulate(rocket)
>>> round(flight.summary["apogee_m"], 1)      # the paper: 80.35 m
78.6
>>> bool(flight.branches["upper"].height_m.max() == flight.summary["apogee_m"])
True

Main entry points: :class:`Rocket` (from a rocket file, TOML text or a dict), :func:`simulate`
(one flight: :class:`Flight`), and the studies :func:`sweep`, :func:`optimize` and
:func:`monte_carlo`, which can run in shards that :func:`merge` puts back together exactly;
the test stand: :func:`thrust` (one stage fired on a stand, :class:`ThrustTest`, with
measured records beside it) and :func:`read_thrust_record` (:class:`ThrustRecord`);
calibration: :func:`fit` (parameters fitted to observed figures and thrust records,
:class:`Fit`).
Bad input raises :class:`RocketError` (a ``ValueError``) with the CLI's
message; a flight that cannot be completed raises :class:`FlightError`.
"""

from __future__ import annotations

from . import _core, presets
from ._core import FlightError, RocketError
from ._fit import Fit, FittedParameter, fit
from ._flight import Branch, Branches, Flight, simulate
from ._rocket import Rocket
from ._studies import (
    Distribution,
    MonteCarloResult,
    OptimizeResult,
    SweepResult,
    merge,
    monte_carlo,
    normal,
    optimize,
    sweep,
    truncated_normal,
    uniform,
)
from ._thrust import (
    MeasuredThrust,
    ProcessedRecord,
    ThrustMetrics,
    ThrustRecord,
    ThrustTest,
    read_thrust_record,
    thrust,
)

__version__: str = _core.__version__

#: The figures a study can report or optimise, each with its unit in its name.
FIGURES: tuple[str, ...] = tuple(_core.FIGURES)

__all__ = [
    "FIGURES",
    "Branch",
    "Branches",
    "Distribution",
    "Fit",
    "FittedParameter",
    "Flight",
    "FlightError",
    "MeasuredThrust",
    "MonteCarloResult",
    "OptimizeResult",
    "ProcessedRecord",
    "Rocket",
    "RocketError",
    "SweepResult",
    "ThrustMetrics",
    "ThrustRecord",
    "ThrustTest",
    "fit",
    "merge",
    "monte_carlo",
    "normal",
    "optimize",
    "presets",
    "read_thrust_record",
    "simulate",
    "sweep",
    "thrust",
    "truncated_normal",
    "uniform",
]

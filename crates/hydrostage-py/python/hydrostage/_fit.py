"""Calibration: rocket parameters fitted by least squares to measurements, with their
uncertainties, as ``hydrostage fit`` does (``hydrostage::studies::fit``).

:func:`fit` takes observed flight figures (``apogee_m=76.67±0.62``) and measured thrust
records of one stage on a test stand, and answers a :class:`Fit`: each parameter's value
and standard deviation (``math.inf`` when the data do not constrain it), whether it is
identifiable, the residuals before and after, and :meth:`Fit.to_dict`, exactly what
``hydrostage fit --format json`` prints. Everything is SI.
"""

from __future__ import annotations

import copy
import json
import math
import os
from dataclasses import dataclass
from typing import Any, Dict, List, Mapping, Optional, Sequence, Tuple, Union

from . import _checks, _core
from ._rocket import Rocket
from ._thrust import (
    MOVING_AVERAGE_S,
    THRESHOLD_N,
    ZERO_WINDOW_S,
    _SETTINGS,
    ThrustRecord,
    _processing_args,
    _rocket,
    read_thrust_record,
)

#: The comparisons of thrust records with the prediction.
COMPARES = ("curve", "metrics")


@dataclass(frozen=True)
class FittedParameter:
    """One fitted parameter (SI): ``path``, ``value``, ``std`` (its standard deviation from
    the fit's covariance; ``math.inf`` when the data do not constrain it), ``bootstrap_std``
    (the spread over bootstrap refits, None without them), ``start`` (the rocket's own
    value, where the fit began), ``lower``, ``upper`` (the bounds), ``at_bound``,
    ``identifiable`` and ``note`` (why it is not, or None)."""

    path: str
    value: float
    std: float
    bootstrap_std: Optional[float]
    start: float
    lower: float
    upper: float
    at_bound: bool
    identifiable: bool
    note: Optional[str]


def _inf(x: Optional[float]) -> float:
    return math.inf if x is None else x


class Fit:
    """A fit's result, with the keys of ``hydrostage fit --format json``:

    - ``parameters``: a :class:`FittedParameter` each, in the order given;
    - ``observed``: per observed figure a dict (``figure``, ``observed``, ``sd``,
      ``before``, ``after``); ``records``: per thrust record a dict (its measured figures,
      ``rms_before_n``, ``rms_after_n``, ``points``, ``autocorrelation``, ``shift_s``);
      ``predicted``: the stand's predicted figures ``before`` and ``after`` (None without
      records); ``weights``: the standard deviations the records were weighed with;
    - ``chi_square``, ``residual_count``, ``degrees_of_freedom``, ``correlation`` (None
      where undefined), ``iterations``, ``evaluations``, ``converged``, ``well_posed``,
      ``warnings``, ``model``, ``integrator``;
    - :meth:`to_dict`: exactly what the CLI prints.
    """

    parameters: List[FittedParameter]

    def __init__(self, rocket: Rocket, answer: Mapping[str, Any]) -> None:
        self.rocket = rocket
        self._answer: Dict[str, Any] = dict(answer)
        self.parameters = [
            FittedParameter(
                path=p["path"],
                value=p["value"],
                std=_inf(p["std"]),
                bootstrap_std=p["bootstrap_std"],
                start=p["start"],
                lower=p["lower"],
                upper=p["upper"],
                at_bound=p["at_bound"],
                identifiable=p["identifiable"],
                note=p["note"],
            )
            for p in answer["parameters"]
        ]

    def __getattr__(self, name: str) -> Any:
        answer = self.__dict__.get("_answer", {})
        if name in answer and name != "parameters":
            return copy.deepcopy(answer[name])
        raise AttributeError(name)

    def to_dict(self) -> Dict[str, Any]:
        """Exactly what ``hydrostage fit --format json`` prints (``std`` None where the
        data do not constrain a parameter); a copy."""
        return copy.deepcopy(self._answer)

    def __repr__(self) -> str:
        shown = ", ".join(
            f"{p.path}={p.value:.6g}±{p.std:.3g}" if p.identifiable
            else f"{p.path}={p.value:.6g} (not identifiable)"
            for p in self.parameters
        )
        return f"Fit({shown}, well_posed={self._answer['well_posed']})"


def _pairs(value: Any, arg: str, key: str, pair: Tuple[str, str], text: str) -> list:
    """A ``{key: (first, second)}`` dict as ``(key, first, second)`` tuples, or a list of
    strings in the CLI's text form (``text``) as it is; ``arg`` names the argument."""
    if isinstance(value, str):
        value = [value]
    if isinstance(value, Mapping):
        out = []
        for k, b in value.items():
            if not isinstance(k, str):
                raise TypeError(f"{arg}: each key is a {key} (str), not {k!r}")
            if isinstance(b, (str, bytes)) or not isinstance(b, Sequence) or len(b) != 2:
                raise TypeError(
                    f"{arg}: {k} must be a ({pair[0]}, {pair[1]}) pair of numbers, not {b!r}"
                )
            out.append(
                (k, _checks.number(f"{arg}.{k}.{pair[0]}", b[0]),
                 _checks.number(f"{arg}.{k}.{pair[1]}", b[1]))
            )
        return out
    if isinstance(value, Sequence) and all(isinstance(v, str) for v in value):
        return list(value)
    raise TypeError(
        f'{arg}: a {{{key}: ({pair[0]}, {pair[1]})}} dict or a list of "{text}" strings, not '
        f"{type(value).__name__}"
    )


def _vary(vary: Any) -> list:
    return _pairs(vary, "vary", "parameter path", ("min", "max"), "PATH=MIN..MAX")


def _observed(observed: Any) -> list:
    if observed is None:
        return []
    return _pairs(observed, "observed", "figure name", ("value", "sd"), "FIGURE=VALUE±SD")


def _records(records: Any) -> List[ThrustRecord]:
    if records is None:
        return []
    if isinstance(records, (str, os.PathLike, ThrustRecord)):
        records = [records]
    if not isinstance(records, Sequence):
        raise TypeError(
            "thrust_records: a list of paths, record texts or ThrustRecords, not "
            f"{type(records).__name__}"
        )
    return [r if isinstance(r, ThrustRecord) else read_thrust_record(r) for r in records]


def fit(
    rocket: Union[None, Rocket, Mapping[str, Any], str, "os.PathLike[str]"] = None,
    vary: Union[Mapping[str, Tuple[float, float]], Sequence[str], None] = None,
    observed: Union[Mapping[str, Tuple[float, float]], Sequence[str], None] = None,
    *,
    thrust_records: Optional[Sequence[Union[ThrustRecord, str, "os.PathLike[str]"]]] = None,
    stage: int = 1,
    compare: str = "curve",
    thrust_sd_n: Optional[float] = None,
    impulse_sd_n_s: Optional[float] = None,
    burn_time_sd_s: Optional[float] = None,
    threshold_n: float = THRESHOLD_N,
    start_threshold_n: Optional[float] = None,
    zero_window_s: float = ZERO_WINDOW_S,
    baseline: str = "none",
    high_pass: Union[None, str, float] = None,
    moving_average_s: float = MOVING_AVERAGE_S,
    bootstrap: int = 0,
    seed: int = 0,
    max_iterations: int = 200,
    model: Optional[str] = None,
    **settings: Any,
) -> Fit:
    """Fits ``vary`` of ``rocket`` to ``observed`` flight figures and ``thrust_records``, as
    ``hydrostage fit`` does::

        hydrostage.fit(vary={"stage.*.drag_coefficient": (0.2, 1.2)},
                       observed={"apogee_m": (76.67, 0.62)})
        hydrostage.fit(r, ["stage.1.discharge_coefficient=0.5..1"],
                       thrust_records=["rec1.txt", "rec2.txt"])

    ``rocket``: None for the paper's Table 1 rocket, a :class:`Rocket`, a dict in the rocket
    file's schema or a rocket file's path. ``vary``: ``{path: (min, max)}`` in SI, or
    ``"PATH=MIN..MAX"`` strings (units allowed, as the CLI's ``--vary``). ``observed``:
    ``{figure: (value, sd)}`` or ``"FIGURE=VALUE±SD"`` strings, in the figure's SI unit.
    ``thrust_records``: records of ``stage`` on a stand (:class:`ThrustRecord`, paths or
    record texts), processed with ``zero_window_s``, ``threshold_n`` (the burn's end, and
    its start unless ``start_threshold_n`` is given: a start above a stand's shaking before
    the release, as the CLI's ``--start-threshold``), ``baseline``,
    ``high_pass`` and ``moving_average_s`` (as :meth:`ThrustRecord.process`) and compared
    by ``compare``: ``"curve"`` (every sample of the burn, each record with a fitted time
    shift; ``thrust_sd_n`` the sample's standard deviation, estimated when None) or
    ``"metrics"`` (each record's impulse and burn time; ``impulse_sd_n_s``,
    ``burn_time_sd_s``, the records' scatter when None). ``bootstrap`` refits over
    resampled records (seeded by ``seed``) for a second uncertainty.

    ``model``: with thrust records ``"refined"`` unless given (as the CLI), else the
    rocket's own; the other settings (``integrator``, ``dt``, ...) as for
    :func:`hydrostage.simulate`.

    Raises :class:`RocketError` naming the argument (``vary[0]``, ``observed[1]``,
    ``compare``, ``thrust_sd_n``, ...) or the record, and ``TypeError`` for a value of the
    wrong kind.
    """
    unknown = sorted(set(settings) - set(_SETTINGS))
    if unknown:
        raise TypeError(
            f"unknown setting {unknown[0]!r}; the settings are model, {', '.join(_SETTINGS)}"
        )
    if vary is None:
        raise _checks.error("vary", "vary: nothing to fit: give at least one parameter and "
                            "its bounds")
    spec = _vary(vary)
    figures = _observed(observed)
    records = _records(thrust_records)
    if model is None and records:
        model = "refined"
    flown = _rocket(rocket).with_settings(model=model, **settings)
    if not isinstance(compare, str):
        raise TypeError(f"compare must be one of {', '.join(COMPARES)}, not {compare!r}")
    args = _processing_args(zero_window_s, threshold_n, baseline, high_pass, moving_average_s)
    answer = _core.fit(
        flown._core,
        spec,
        figures,
        [r._core for r in records],
        _checks.integer("stage", stage, 0),
        args[1],
        compare,
        _checks.optional_number("thrust_sd_n", thrust_sd_n),
        _checks.optional_number("impulse_sd_n_s", impulse_sd_n_s),
        _checks.optional_number("burn_time_sd_s", burn_time_sd_s),
        args[0],
        *args[2:],
        _checks.integer("bootstrap", bootstrap, 0),
        _checks.integer("seed", seed, 0),
        _checks.integer("max_iterations", max_iterations, 1),
        _checks.optional_number("start_threshold_n", start_threshold_n),
    )
    return Fit(flown, json.loads(answer))

"""Studies: sweeps, optimisation and Monte Carlo (``hydrostage::studies``), as NumPy arrays.

A study coordinate (a *variable*) is a parameter path such as ``"stage.1.water_volume"``
(``stage.N.<field>`` or ``stage.*.<field>``, ``check_valve.pressure_difference``,
``environment.<field>``, ``simulation.<field>``; the wind's ``environment.wind.speed``,
``environment.wind.direction``, ``environment.wind.reference_height``,
``environment.wind.exponent`` (a ``power`` profile's), ``environment.wind.roughness_length``
(a ``log`` profile's); the pad's ``launcher.elevation``, ``launcher.azimuth``,
``launcher.rail_length``, ``launcher.pad_height``; the launch tube's ``launcher.tube_length``,
``launcher.tube_outer_area``, ``launcher.gas_volume``; a parachute's
``stage.N.parachute.<field>`` or ``stage.*.parachute.<field>``, the field one of
``drag_coefficient``, ``area``, ``delay``, ``inflation_time``, ``time``, ``height``,
``max_deploy_speed``: each only on a rocket that has that tube or parachute) or a fixed-total pair
``("stage.1.water_volume", "stage.2.water_volume", 0.0009)``: the first path takes the
value and the second ``total - value``. Values are SI (m³, Pa, kg, ...; angles in
radians).

Every study runs in parallel in Rust with the GIL released; Ctrl-C interrupts it with
``KeyboardInterrupt``. The keyword settings (``model=``, ``dt=``, ...) override the rocket's,
as in :func:`hydrostage.simulate`.

A sweep or a Monte Carlo can fly one *shard* of its points, ``shard=(K, N)`` or ``"K/N"``
(shard K of N, counted from 1, as in the CLI's ``--shard``): the contiguous block of point
(or sample) indices ``floor((K-1) P / N) <= i < floor(K P / N)``, each exactly as the whole
study flies it. :func:`merge` puts the results of every shard back together into the whole
study's result, bit for bit; the results pickle, so the shards can run anywhere (a Dask
cluster: ``examples/dask_montecarlo.py``).
"""

from __future__ import annotations

import json
from dataclasses import dataclass, field
from typing import Any, Dict, List, Mapping, NamedTuple, Optional, Sequence, Tuple, Union

import numpy as np

from . import _checks, _core
from ._core import RocketError
from ._rocket import Rocket, as_rocket

Variable = Union[str, Tuple[str, str, float]]
Shard = Union[str, Tuple[int, int]]

_SETTINGS = ("model", "integrator", "dt", "t_max", "rtol", "atol", "output_interval", "max_steps")


def _flown(rocket: Rocket, settings: Mapping[str, Any], function: str) -> Rocket:
    unknown = sorted(set(settings) - set(_SETTINGS))
    if unknown:
        raise TypeError(
            f"unknown setting {unknown[0]!r}; the settings are {', '.join(_SETTINGS)}"
        )
    return as_rocket(rocket, function).with_settings(**settings)


def _variable(v: Any) -> Variable:
    if isinstance(v, str):
        return v
    if isinstance(v, tuple) and len(v) == 3 and isinstance(v[0], str) and isinstance(v[1], str):
        return (v[0], v[1], _checks.number(f"{v[0]} + {v[1]} total", v[2]))
    raise TypeError(
        f"a study variable is a parameter path or (free_path, dependent_path, total), not {v!r}"
    )


def _shard(shard: Any) -> Union[None, str, Tuple[int, int]]:
    """``None``, ``"K/N"`` or ``(K, N)`` as the native half takes it (it checks the numbers)."""
    if shard is None or isinstance(shard, str):
        return shard
    if (
        isinstance(shard, (tuple, list))
        and len(shard) == 2
        and all(isinstance(x, (int, np.integer)) and not isinstance(x, bool) for x in shard)
    ):
        return (int(shard[0]), int(shard[1]))
    raise TypeError(f'shard is (K, N) or "K/N" (shard K of N, from 1), not {shard!r}')


def _shard_pair(text: Optional[str]) -> Optional[Tuple[int, int]]:
    if text is None:
        return None
    k, n = text.split("/")
    return (int(k), int(n))


def _name(v: Variable) -> str:
    return v if isinstance(v, str) else v[0]


def _values(name: str, v: Any) -> List[float]:
    a = np.asarray(v)
    if a.dtype == bool or a.dtype.kind not in "biuf":
        raise TypeError(f"sweep: the values of {name} must be numbers, not {a.dtype} data")
    return [float(x) for x in a.astype(float).ravel()]


class Distribution(NamedTuple):
    """An uncertain input's distribution, in the input's SI unit: use :func:`normal`,
    :func:`uniform` or :func:`truncated_normal`."""

    kind: str
    params: Tuple[float, ...]


def normal(mean: float, sd: float) -> Distribution:
    """Normal with ``mean`` and standard deviation ``sd`` >= 0 (SI)."""
    n = _checks.number
    return Distribution("normal", (n("normal.mean", mean), n("normal.sd", sd)))


def uniform(lo: float, hi: float) -> Distribution:
    """Uniform on ``[lo, hi]`` (SI)."""
    n = _checks.number
    return Distribution("uniform", (n("uniform.lo", lo), n("uniform.hi", hi)))


def truncated_normal(mean: float, sd: float, lo: float, hi: float) -> Distribution:
    """Normal(``mean``, ``sd``) conditioned on ``[lo, hi]`` (SI)."""
    n = _checks.number
    params = (n("truncated_normal.mean", mean), n("truncated_normal.sd", sd),
              n("truncated_normal.lo", lo), n("truncated_normal.hi", hi))
    return Distribution("truncated_normal", params)


@dataclass(frozen=True)
class SweepResult:
    """A finished sweep. Arrays are shaped like the sweep: ``(n,)`` for one axis,
    ``(rows, cols)`` for a grid (the second axis varies fastest).

    - ``axes``: each axis' variable (its free path) → its values, SI;
    - ``columns``: every path a point sets (a fixed-total pair gives two);
    - ``values``: ``shape + (len(columns),)``, what each point set, SI;
    - ``figures``: figure name → array (``apogee_m``, ``apogee_time_s``,
      ``max_velocity_m_s``, ``max_acceleration_m_s2``, ``flight_time_s``,
      ``separation_time_s``), NaN where the flight failed (or, for the separation time,
      never separated); also as attributes, ``result.apogee_m``;
    - ``ok``, ``no_lift_off``, ``no_separation``: bool arrays;
    - ``errors``: ``(flat index, message)`` for each point that failed (an invalid value is
      a failed point, not an exception);
    - for one shard (``sweep(..., shard=(K, N))``): ``shard`` ``(K, N)``, ``indices`` the
      flat indices of its points, and every array flat over those points (``values``
      ``(len(indices), len(columns))``); ``shape`` stays the whole sweep's. ``study``
      identifies the sweep for :func:`merge`. All three are None for a whole sweep.
    """

    axes: Dict[str, np.ndarray]
    columns: List[str]
    shape: Tuple[int, ...]
    values: np.ndarray
    figures: Dict[str, np.ndarray]
    ok: np.ndarray
    no_lift_off: np.ndarray
    no_separation: np.ndarray
    errors: List[Tuple[int, str]]
    shard: Optional[Tuple[int, int]] = None
    indices: Optional[np.ndarray] = None
    study: Optional[str] = None

    def __getattr__(self, name: str) -> np.ndarray:
        figures = self.__dict__.get("figures", {})
        if name in figures:
            return figures[name]
        raise AttributeError(name)

    def best(self, figure: str = "apogee_m", goal: str = "max") -> Tuple[Tuple[int, ...], float]:
        """The index (into ``shape``) of the best point for ``figure`` and its value; the
        first of equals. Raises ``ValueError`` if no point has the figure."""
        a = self.figures[figure].ravel()
        if np.all(np.isnan(a)):
            raise ValueError(f"no point of the sweep has {figure}")
        at = int(np.nanargmax(a) if goal.startswith("max") else np.nanargmin(a))
        flat = at if self.indices is None else int(self.indices[at])
        index = tuple(int(i) for i in np.unravel_index(flat, self.shape))
        return index, float(a[at])

    def to_pandas(self):
        """One row per point: the columns' values, the figures and the flags."""
        import pandas as pd

        n = int(self.ok.size)
        data: Dict[str, Any] = {c: self.values.reshape(n, -1)[:, i] for i, c in enumerate(self.columns)}
        data.update({k: v.ravel() for k, v in self.figures.items()})
        data.update(ok=self.ok.ravel(), no_lift_off=self.no_lift_off.ravel(),
                    no_separation=self.no_separation.ravel())
        return pd.DataFrame(data)


def sweep(
    rocket: Rocket,
    axes: Mapping[Variable, Any],
    *,
    shard: Optional[Shard] = None,
    **settings: Any,
) -> SweepResult:
    """Flies ``rocket`` at every point of one axis, or of a grid of two.

    ``axes`` maps each variable to its values (SI; any array-like)::

        hydrostage.sweep(r, {"stage.1.water_volume": np.linspace(0.0003, 0.0012, 10)})
        hydrostage.sweep(r, {"stage.*.pressure": [6e5, 7e5, 8e5],
                             "check_valve.pressure_difference": [2e5, 3e5]})   # 3 × 2 grid

    ``shard=(K, N)`` (or ``"K/N"``) flies only shard K of N of the points, row-major (see
    the module docs); :func:`merge` of every shard's result is the whole sweep's.

    Raises :class:`RocketError` for an unknown path, a path the rocket lacks (a stage, a
    launch tube or a parachute it does not have), no values, or
    a shard that is not one (K = 0, K > N, N = 0).
    """
    if not isinstance(axes, Mapping):
        raise TypeError("axes maps each variable to its values: {path: values}")
    r = _flown(rocket, settings, "sweep")
    spec = []
    for k, v in axes.items():
        var = _variable(k)
        spec.append((var, _values(_name(var), v)))
    raw = _core.sweep(r._core, spec, _shard(shard))
    shape = tuple(raw["shape"])
    cols = raw["columns"]
    part = "shard" in raw

    def shaped(a: np.ndarray) -> np.ndarray:
        return a if part else a.reshape(shape)

    return SweepResult(
        axes={_name(v): np.asarray(vals) for v, vals in spec},
        columns=cols,
        shape=shape,
        values=raw["values"] if part else raw["values"].reshape(shape + (len(cols),)),
        figures={k: shaped(v) for k, v in raw["figures"].items()},
        ok=shaped(raw["ok"]),
        no_lift_off=shaped(raw["no_lift_off"]),
        no_separation=shaped(raw["no_separation"]),
        errors=[(int(i), m) for i, m in raw["errors"]],
        shard=_shard_pair(raw.get("shard")),
        indices=raw.get("indices"),
        study=raw.get("study"),
    )


@dataclass(frozen=True)
class OptimizeResult:
    """The best design found.

    - ``x``: each variable (its free path) → its value at the optimum, SI;
    - ``objective``: the figure there (its unit is in its name);
    - ``columns``: every path the variables set → its value there (a pair gives two);
    - ``evaluations``, ``iterations``, ``method`` (``"brent"`` for one variable,
      ``"nelder-mead"`` for several), ``converged`` (met its tolerance, not just its
      iteration limit);
    - ``path_x`` ``(evaluations, len(x))`` and ``path_objective`` ``(evaluations,)``: every
      evaluation in order;
    - ``summary``: the flight at the optimum, as ``hydrostage simulate --format json``;
    - ``rocket``: the rocket at the optimum.
    """

    x: Dict[str, float]
    objective: float
    columns: Dict[str, float]
    evaluations: int
    iterations: int
    method: str
    converged: bool
    path_x: np.ndarray
    path_objective: np.ndarray
    summary: Dict[str, Any]
    rocket: Rocket


def optimize(
    rocket: Rocket,
    bounds: Mapping[Variable, Tuple[float, float]],
    figure: str = "apogee_m",
    goal: str = "max",
    *,
    max_iterations: int = 200,
    x_tolerance: float = 1e-5,
    f_tolerance: float = 1e-9,
    **settings: Any,
) -> OptimizeResult:
    """The best ``figure`` for ``goal`` (``"max"`` or ``"min"``) over bounded variables::

        hydrostage.optimize(r, {"stage.1.water_volume": (0.0003, 0.0012)})

    One variable: Brent's method (stops when the bracket is ``x_tolerance`` of the range);
    several: Nelder–Mead in the box (stops when the simplex's figures spread less than
    ``f_tolerance``); at most ``max_iterations``. Deterministic.

    Raises :class:`RocketError` for bad bounds or settings, a path the rocket lacks (a stage,
    a launch tube or a parachute it does not have), or when a flight inside the bounds fails
    (choose bounds inside which every design is valid).
    """
    r = _flown(rocket, settings, "optimize")
    if not isinstance(bounds, Mapping):
        raise TypeError(
            f"optimize: bounds maps each variable to its (low, high) pair, not "
            f"{type(bounds).__name__}"
        )
    spec = []
    for k, b in bounds.items():
        var = _variable(k)
        name = _name(var)
        if isinstance(b, (str, bytes)) or not isinstance(b, Sequence) and not isinstance(
            b, np.ndarray
        ):
            raise TypeError(
                f"optimize: the bounds of {name} must be a (low, high) pair of numbers, "
                f"not {type(b).__name__}"
            )
        if len(b) != 2:
            raise TypeError(
                f"optimize: the bounds of {name} must be a (low, high) pair of numbers, "
                f"not {len(b)} values"
            )
        lo = _checks.number(f"optimize.{name}.low", b[0])
        hi = _checks.number(f"optimize.{name}.high", b[1])
        spec.append((var, lo, hi))
    raw = _core.optimize(
        r._core,
        spec,
        _checks.string("figure", figure),
        _checks.string("goal", goal),
        _checks.integer("optimize.max_iterations", max_iterations, 1),
        _checks.number("optimize.x_tolerance", x_tolerance),
        _checks.number("optimize.f_tolerance", f_tolerance),
    )
    names = [_name(v) for v, _, _ in spec]
    return OptimizeResult(
        x={n: float(v) for n, v in zip(names, raw["x"])},
        objective=raw["objective"],
        columns={c: float(v) for c, v in zip(raw["columns"], raw["column_values"])},
        evaluations=raw["evaluations"],
        iterations=raw["iterations"],
        method=raw["method"],
        converged=raw["converged"],
        path_x=raw["path_x"],
        path_objective=raw["path_objective"],
        summary=json.loads(raw["summary_json"]),
        rocket=Rocket._wrap(raw["rocket"]),
    )


@dataclass(frozen=True)
class MonteCarloResult:
    """What a Monte Carlo comes to.

    - counts: ``samples``, ``succeeded``, ``failures`` (of which ``invalid_inputs``: a draw
      the rocket rejects), ``no_lift_off_count``, ``no_separation_count``; ``first_failure``
      ``(index, message)`` or None; ``seed``;
    - ``stats``: figure → ``{count, mean, std, min, max, p5, p50, p95}`` over the samples
      that succeeded (percentiles to ``percentile_relative_accuracy``);
      ``input_stats``: the same for each column drawn;
    - ``landing``: branch (``"main"``, ``"spent-stage-1"``, ...) → its landing dispersion
      over the samples that succeeded, keyed as ``hydrostage montecarlo --format json``'s
      ``landing`` (NaN where that has null): ``flights`` (in which the body flew),
      ``landed``, ``not_landed``; ``mean_x_m``, ``mean_y_m`` (m east, north of the pad),
      ``mean_range_m``, ``mean_bearing_deg`` (degrees clockwise from north); ``sd_x_m``,
      ``sd_y_m``, ``covariance_xy_m2``, ``correlation``; ``ellipse_1sigma`` and
      ``ellipse_95``, each ``{semi_major_m, semi_minor_m, orientation_deg}`` (the major
      axis's bearing, in [0, 180)); ``cep_m``, the circular error probable of the bivariate
      normal with that covariance (the radius about the mean holding half its landings);
    - with ``keep_samples``: ``columns``, ``values`` ``(samples, len(columns))`` the drawn
      inputs (SI), ``figures`` figure → ``(samples,)`` (NaN where failed), ``ok``,
      ``no_lift_off``, ``no_separation`` bool arrays, ``landings`` branch → ``(samples, 2)``
      landing points (x east, y north, m; NaN where the body did not land or fly); else
      these are None;
    - for one shard (``monte_carlo(..., shard=(K, N))``): ``shard`` ``(K, N)``, ``indices``
      its sample indices, and everything above over those samples only (``samples`` is
      their number); ``partial`` holds, as JSON text, what :func:`merge` needs (the study,
      and the exact accumulators of every statistic). All three are None for a whole run.
    """

    samples: int
    succeeded: int
    failures: int
    invalid_inputs: int
    no_lift_off_count: int
    no_separation_count: int
    first_failure: Optional[Tuple[int, str]]
    seed: int
    percentile_relative_accuracy: float
    columns: List[str]
    stats: Dict[str, Dict[str, float]]
    input_stats: Dict[str, Dict[str, float]]
    landing: Dict[str, Dict[str, Any]]
    values: Optional[np.ndarray] = None
    figures: Optional[Dict[str, np.ndarray]] = None
    ok: Optional[np.ndarray] = None
    no_lift_off: Optional[np.ndarray] = None
    no_separation: Optional[np.ndarray] = None
    landings: Optional[Dict[str, np.ndarray]] = None
    errors: List[Tuple[int, str]] = field(default_factory=list)
    shard: Optional[Tuple[int, int]] = None
    indices: Optional[np.ndarray] = None
    partial: Optional[str] = None


def _distribution(d: Any) -> Tuple[str, List[float]]:
    if isinstance(d, Distribution):
        return d.kind, list(d.params)
    if isinstance(d, (tuple, list)) and d and isinstance(d[0], str):
        return d[0], [_checks.number(f"{d[0]} parameter {i}", x) for i, x in enumerate(d[1:], 1)]
    raise TypeError(
        f"a distribution is hydrostage.normal(...), uniform(...) or truncated_normal(...), not {d!r}"
    )


def _stats(items: Sequence[Mapping[str, Any]]) -> Dict[str, Dict[str, float]]:
    return {s["name"]: {k: v for k, v in s.items() if k != "name"} for s in items}


def monte_carlo(
    rocket: Rocket,
    uncertain: Mapping[Variable, Any],
    samples: int = 1000,
    seed: int = 0,
    *,
    chunk_size: int = 256,
    percentile_relative_accuracy: float = 1e-4,
    keep_samples: bool = True,
    shard: Optional[Shard] = None,
    **settings: Any,
) -> MonteCarloResult:
    """``samples`` flights with the ``uncertain`` inputs drawn afresh for each::

        hydrostage.monte_carlo(r, {"stage.*.pressure": hydrostage.normal(810400, 5000),
                                   "stage.1.water_volume": hydrostage.uniform(0.00055, 0.00065)},
                                samples=2000, seed=1)

    Reproducible: sample i depends only on ``seed`` and i (not on threads or
    ``chunk_size``, which only sets how many flights run between checks for Ctrl-C).
    A sample whose draw is invalid or whose flight fails is counted, not raised; a path the
    rocket lacks (a stage, a launch tube or a parachute it does not have) raises
    :class:`RocketError` before any flight.

    ``shard=(K, N)`` (or ``"K/N"``) flies only shard K of N of the sample indices (see the
    module docs); :func:`merge` of every shard's result is the whole run's, bit for bit.
    """
    r = _flown(rocket, settings, "monte_carlo")
    if not isinstance(uncertain, Mapping):
        raise TypeError(
            f"monte_carlo: uncertain maps each variable to its distribution, not "
            f"{type(uncertain).__name__}"
        )
    spec = []
    for k, d in uncertain.items():
        kind, params = _distribution(d)
        spec.append((_variable(k), kind, params))
    samples = _checks.integer("monte_carlo.samples", samples, 1)
    seed = _checks.integer("monte_carlo.seed", seed, 0)
    chunk_size = _checks.integer("monte_carlo.chunk_size", chunk_size, 1)
    raw = _core.monte_carlo(
        r._core,
        spec,
        samples,
        seed,
        chunk_size,
        _checks.number("monte_carlo.percentile_relative_accuracy", percentile_relative_accuracy),
        bool(keep_samples),
        _shard(shard),
    )
    kept: Dict[str, Any] = {}
    if keep_samples:
        kept = dict(
            values=raw["values"],
            figures=raw["figures"],
            ok=raw["ok"],
            no_lift_off=raw["no_lift_off"],
            no_separation=raw["no_separation"],
            landings=raw["landings"],
            errors=[(int(i), m) for i, m in raw["errors"]],
        )
    part: Dict[str, Any] = {}
    if "shard" in raw:
        k, n = _shard_pair(raw["shard"])
        # The library's rule for the block of shard K of N (module docs).
        start, end = (k - 1) * samples // n, k * samples // n
        part = dict(shard=(k, n), indices=np.arange(start, end), partial=raw["partial"])
    return _monte_carlo_result(raw, kept, part)


def _monte_carlo_result(
    raw: Mapping[str, Any], kept: Mapping[str, Any], part: Mapping[str, Any]
) -> MonteCarloResult:
    ff = raw["first_failure"]
    return MonteCarloResult(
        samples=raw["samples"],
        succeeded=raw["succeeded"],
        failures=raw["failures"],
        invalid_inputs=raw["invalid_inputs"],
        no_lift_off_count=raw["no_lift_off_count"],
        no_separation_count=raw["no_separation_count"],
        first_failure=None if ff is None else (int(ff[0]), ff[1]),
        seed=raw["seed"],
        percentile_relative_accuracy=raw["percentile_relative_accuracy"],
        columns=raw["columns"],
        stats=_stats(raw["figure_stats"]),
        input_stats=_stats(raw["input_stats"]),
        landing={d["branch"]: {k: v for k, v in d.items() if k != "branch"}
                 for d in raw["dispersion"]},
        **kept,
        **part,
    )


def merge(parts: Sequence[Any]) -> Any:
    """The whole study from the results of every shard of one sweep or Monte Carlo (each
    from ``sweep(..., shard=(K, N))`` or ``monte_carlo(..., shard=(K, N))``), in any order:
    equal to the study run whole, bit for bit (the Monte Carlo's statistics merge exactly
    from their accumulators; kept samples and sweep points concatenate in index order).

    Raises :class:`RocketError` for parts of different studies (another rocket, settings,
    axes or inputs, seed, N), a shard missing or given twice, or a result that is not a
    shard's; ``TypeError`` for parts that are not study results.
    """
    parts = list(parts)
    if parts and all(isinstance(p, SweepResult) for p in parts):
        return _merge_sweeps(parts)
    if all(isinstance(p, MonteCarloResult) for p in parts):
        return _merge_monte_carlos(parts)
    kinds = sorted({type(p).__name__ for p in parts})
    raise TypeError(
        f"merge: the parts are the results of every shard of one sweep (SweepResult) or "
        f"Monte Carlo (MonteCarloResult), not {', '.join(kinds)}"
    )


def _not_a_shard(i: int, what: str) -> RocketError:
    return _checks.error(
        "parts",
        f"parts[{i}] is a whole {what}, not a shard's result: run each shard with "
        f"shard=(K, N)",
    )


def _merge_sweeps(parts: List[SweepResult]) -> SweepResult:
    for i, p in enumerate(parts):
        if p.shard is None:
            raise _not_a_shard(i, "sweep")
    order = _core.merge_sweep(
        [(p.study, f"{p.shard[0]}/{p.shard[1]}", p.columns, list(p.shape),
          [int(x) for x in p.indices]) for p in parts]
    )
    first = parts[0]
    shape = first.shape
    pieces = [parts[i] for i in order]

    def joined(get) -> np.ndarray:
        return np.concatenate([get(p) for p in pieces])

    cols = first.columns
    return SweepResult(
        axes=first.axes,
        columns=cols,
        shape=shape,
        values=joined(lambda p: p.values).reshape(shape + (len(cols),)),
        figures={k: joined(lambda p, k=k: p.figures[k]).reshape(shape) for k in first.figures},
        ok=joined(lambda p: p.ok).reshape(shape),
        no_lift_off=joined(lambda p: p.no_lift_off).reshape(shape),
        no_separation=joined(lambda p: p.no_separation).reshape(shape),
        errors=[e for p in pieces for e in p.errors],
    )


def _merge_monte_carlos(parts: List[MonteCarloResult]) -> MonteCarloResult:
    for i, p in enumerate(parts):
        if p.partial is None:
            raise _not_a_shard(i, "Monte Carlo")
    raw = _core.merge_monte_carlo([p.partial for p in parts])
    kept_by = {p.values is not None for p in parts}
    if len(kept_by) > 1:
        raise _checks.error(
            "parts", "some parts kept their samples and some did not (keep_samples): all or none"
        )
    kept: Dict[str, Any] = {}
    if kept_by == {True}:
        pieces = sorted(parts, key=lambda p: p.shard[0])

        def joined(get) -> np.ndarray:
            return np.concatenate([get(p) for p in pieces])

        kept = dict(
            values=joined(lambda p: p.values),
            figures={k: joined(lambda p, k=k: p.figures[k]) for k in pieces[0].figures},
            ok=joined(lambda p: p.ok),
            no_lift_off=joined(lambda p: p.no_lift_off),
            no_separation=joined(lambda p: p.no_separation),
            landings={k: joined(lambda p, k=k: p.landings[k]) for k in pieces[0].landings},
            errors=[e for p in pieces for e in p.errors],
        )
    return _monte_carlo_result(raw, kept, {})

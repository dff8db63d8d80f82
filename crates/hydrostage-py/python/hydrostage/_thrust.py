"""The test stand: measured thrust records and the static test of one stage.

:func:`read_thrust_record` reads a load-cell record (the ASEN test-stand text format or a
CSV with units in its header) into a :class:`ThrustRecord`; :meth:`ThrustRecord.process`
zeroes, starts, corrects and smooths it (``hydrostage::measured``); :func:`thrust` fires one
stage on the stand (``hydrostage::studies::thrust``) and puts records beside it, as
``hydrostage thrust --measured`` does. Everything is SI: s, N, N·s, kg, Pa.
"""

from __future__ import annotations

import copy
import json
import os
from dataclasses import dataclass
from typing import Any, Dict, List, Mapping, Optional, Sequence, Tuple, Union

import numpy as np

from . import _checks, _core
from ._rocket import Rocket, as_rocket

#: The CLI's defaults: the zero over the first 0.25 s, the burn above 5 N, a 20 ms moving
#: average (``hydrostage thrust --zero-window``, ``--threshold``, ``--moving-average``).
ZERO_WINDOW_S = 0.25
THRESHOLD_N = 5.0
MOVING_AVERAGE_S = 0.02

#: The baselines :meth:`ThrustRecord.process` takes.
BASELINES = ("none", "constant", "linear")

#: The source name of record text given as a string.
TEXT_SOURCE = "<string>"

_SETTINGS = ("integrator", "dt", "t_max", "rtol", "atol", "output_interval", "max_steps")


def _frozen(a: np.ndarray) -> np.ndarray:
    a.flags.writeable = False
    return a


@dataclass(frozen=True)
class ThrustMetrics:
    """What is read from a thrust curve, the burn being where the thrust stands at or above
    ``threshold_n`` (both ends interpolated between samples):

    ``impulse_n_s`` (over the burn), ``burn_time_s``, ``peak_thrust_n`` (the largest sample),
    ``peak_thrust_20ms_n`` (the largest mean over any 20 ms), ``mean_thrust_n`` (impulse /
    burn time), ``start_s`` (the burn's start in the curve's time), ``burn_ended`` (False if
    the thrust is still above the threshold at the curve's end), ``threshold_n``.
    """

    impulse_n_s: float
    burn_time_s: float
    peak_thrust_n: float
    peak_thrust_20ms_n: float
    mean_thrust_n: float
    start_s: float
    burn_ended: bool
    threshold_n: float


def _metrics(d: Mapping[str, Any]) -> ThrustMetrics:
    return ThrustMetrics(**d)


@dataclass(frozen=True)
class ProcessedRecord:
    """A processed record: the curve and everything the processing used.

    - ``time_s``: time since the start (the zeroed thrust first reaching the threshold), s;
      ``thrust_n``: after the zero, the high-pass correction and the baseline, N;
      ``smoothed_n``: ``thrust_n`` under the moving average, N;
    - ``start_s``: the start in the record's own time, s; ``zero_n``: the zero subtracted
      (the raw mean over ``zero_window_s``, a pair of record times, s); ``noise_n``: the
      zeroed thrust's RMS over that window, N;
    - ``baseline`` (``"none"``, ``"constant"``, ``"linear"``), ``post_burn_level_n`` (the
      level 1–2 s after the start that it takes off; None without one), ``ramp_end_s``
      (where the linear baseline reaches it);
    - ``high_pass_time_constant_s``: the time constant undone, s (None without a
      correction); ``high_pass_fit``: for a fitted one, ``(time_constant_s, from_s, to_s,
      depth_n, samples)`` of the recovery fit;
    - ``moving_average_s``, ``threshold_n``: the settings;
    - ``metrics``: the curve's :class:`ThrustMetrics`.
    """

    name: str
    time_s: np.ndarray
    thrust_n: np.ndarray
    smoothed_n: np.ndarray
    start_s: float
    zero_n: float
    zero_window_s: Tuple[float, float]
    noise_n: float
    baseline: str
    post_burn_level_n: Optional[float]
    ramp_end_s: Optional[float]
    high_pass_time_constant_s: Optional[float]
    high_pass_fit: Optional[Tuple[float, float, float, float, int]]
    moving_average_s: float
    threshold_n: float
    metrics: ThrustMetrics


def _processed(d: Mapping[str, Any]) -> ProcessedRecord:
    return ProcessedRecord(
        name=d["name"],
        time_s=_frozen(d["time_s"]),
        thrust_n=_frozen(d["thrust_n"]),
        smoothed_n=_frozen(d["smoothed_n"]),
        start_s=d["start_s"],
        zero_n=d["zero_n"],
        zero_window_s=tuple(d["zero_window_s"]),
        noise_n=d["noise_n"],
        baseline=d["baseline"],
        post_burn_level_n=d["post_burn_level_n"],
        ramp_end_s=d["ramp_end_s"],
        high_pass_time_constant_s=d["high_pass_time_constant_s"],
        high_pass_fit=d["high_pass_fit"],
        moving_average_s=d["moving_average_s"],
        threshold_n=d["threshold_n"],
        metrics=_metrics(d["metrics"]),
    )


def _processing_args(
    zero_window_s: Any, threshold_n: Any, baseline: Any, high_pass: Any, moving_average_s: Any
) -> tuple:
    """The processing arguments as the native half takes them, or TypeError/RocketError."""
    if not isinstance(baseline, str):
        raise TypeError(f"baseline must be one of {', '.join(BASELINES)}, not {baseline!r}")
    if high_pass is None:
        hp: Tuple[str, Optional[float]] = ("none", None)
    elif isinstance(high_pass, str):
        if high_pass != "fit":
            raise _checks.error(
                "high_pass",
                f'high_pass: "{high_pass}" is not allowed: expected None, "fit" or a time '
                "constant in seconds",
            )
        hp = ("fit", None)
    else:
        hp = ("given", _checks.number("high_pass", high_pass))
    return (
        _checks.number("zero_window_s", zero_window_s),
        _checks.number("threshold_n", threshold_n),
        baseline,
        hp[0],
        hp[1],
        _checks.number("moving_average_s", moving_average_s),
    )


class ThrustRecord:
    """One measured thrust curve, validated: ``time_s`` (s, strictly increasing) and
    ``thrust_n`` (N) as read-only NumPy arrays, with what its source says of the test:
    ``sample_rate_hz``, ``water_mass_kg``, ``gauge_pressure_pa`` (None where it says
    nothing), and its ``name``.

    Read one with :func:`read_thrust_record`, or build one from arrays with
    :meth:`from_arrays`.
    """

    __slots__ = ("_core", "time_s", "thrust_n")

    def __init__(self, core: "_core.ThrustRecord") -> None:
        self._core = core
        self.time_s: np.ndarray = _frozen(core.time_s)
        self.thrust_n: np.ndarray = _frozen(core.thrust_n)

    @classmethod
    def from_arrays(
        cls,
        time_s: Any,
        thrust_n: Any,
        *,
        name: str = "<arrays>",
        sample_rate_hz: Optional[float] = None,
        water_mass_kg: Optional[float] = None,
        gauge_pressure_pa: Optional[float] = None,
    ) -> "ThrustRecord":
        """A record of ``thrust_n`` (N) at ``time_s`` (s), any array-likes of numbers.

        Raises :class:`RocketError` naming the field (``thrust_record.time_s[i]``, ...) for
        lengths that differ, fewer than 8 samples, times not increasing or values not finite.
        """
        n = _checks.optional_number
        return cls(
            _core.ThrustRecord.from_arrays(
                _checks.string("name", name) or "",
                _float_array("time_s", time_s),
                _float_array("thrust_n", thrust_n),
                n("sample_rate_hz", sample_rate_hz),
                n("water_mass_kg", water_mass_kg),
                n("gauge_pressure_pa", gauge_pressure_pa),
            )
        )

    @property
    def name(self) -> str:
        """The record's name: its file name, or the name it was given."""
        return self._core.name

    @property
    def sample_rate_hz(self) -> Optional[float]:
        """The sampling rate its source states, Hz."""
        return self._core.sample_rate_hz

    @property
    def water_mass_kg(self) -> Optional[float]:
        """The water mass its source states, kg."""
        return self._core.water_mass_kg

    @property
    def gauge_pressure_pa(self) -> Optional[float]:
        """The charge's gauge pressure its source states, Pa."""
        return self._core.gauge_pressure_pa

    def process(
        self,
        zero_window_s: float = ZERO_WINDOW_S,
        threshold_n: float = THRESHOLD_N,
        baseline: str = "none",
        high_pass: Union[None, str, float] = None,
        moving_average_s: float = MOVING_AVERAGE_S,
    ) -> ProcessedRecord:
        """The record made a thrust curve, as ``hydrostage thrust --measured`` makes it.

        In order: the zero (the mean of the first ``zero_window_s`` s) is subtracted; the
        start is where the zeroed thrust first reaches ``threshold_n`` N, and the time's
        origin is put there; a first-order high-pass signal chain is undone (``high_pass``:
        None for none, ``"fit"`` to fit its time constant from the recovery after the burn,
        or the time constant in s); the ``baseline`` is taken off (``"none"``,
        ``"constant"``: the post-burn level 1–2 s after the start, ``"linear"``: rising from
        zero at the start to that level at the burn's end); a copy is smoothed by a centred
        moving mean of ``moving_average_s`` s. The metrics read the burn with ``threshold_n``.

        Raises :class:`RocketError` naming the record and the setting (a value out of range,
        a record that never reaches the threshold, a recovery that cannot be fitted).
        """
        args = _processing_args(zero_window_s, threshold_n, baseline, high_pass, moving_average_s)
        return _processed(self._core.process(*args))

    def __len__(self) -> int:
        return len(self.time_s)

    def __eq__(self, other: object) -> bool:
        if not isinstance(other, ThrustRecord):
            return NotImplemented
        return (
            (self.name, self.sample_rate_hz, self.water_mass_kg, self.gauge_pressure_pa)
            == (other.name, other.sample_rate_hz, other.water_mass_kg, other.gauge_pressure_pa)
            and np.array_equal(self.time_s, other.time_s)
            and np.array_equal(self.thrust_n, other.thrust_n)
        )

    __hash__ = None  # type: ignore[assignment]

    def __reduce__(self):
        return (
            _rebuild,
            (self.name, self.time_s, self.thrust_n, self.sample_rate_hz, self.water_mass_kg,
             self.gauge_pressure_pa),
        )

    def __repr__(self) -> str:
        return f"ThrustRecord({self.name!r}, {len(self)} samples)"


def _rebuild(name, time_s, thrust_n, sample_rate_hz, water_mass_kg, gauge_pressure_pa):
    return ThrustRecord.from_arrays(
        time_s, thrust_n, name=name, sample_rate_hz=sample_rate_hz,
        water_mass_kg=water_mass_kg, gauge_pressure_pa=gauge_pressure_pa,
    )


def _float_array(name: str, values: Any) -> np.ndarray:
    a = np.asarray(values)
    if a.dtype == bool or a.dtype.kind not in "biuf":
        raise TypeError(f"{name} must be numbers, not {a.dtype} data")
    if a.ndim != 1:
        raise TypeError(f"{name} must be one-dimensional, not of shape {a.shape}")
    return np.ascontiguousarray(a, dtype=float)


def read_thrust_record(
    path_or_text: Union[str, "os.PathLike[str]"], name: Optional[str] = None
) -> ThrustRecord:
    """Reads a measured thrust record from a file (a path) or from its text.

    Two formats, told by the first non-blank line: the test-stand text format (``%`` header
    lines giving the sampling frequency, ``% Water: 1000 grams``, ``% Pressure: 40 (psi)``;
    tab-separated lbf columns, the summed load read), or a CSV whose header names a time and
    a thrust column with their units (``time_s`` or ``time_ms``; ``thrust_n``,
    ``thrust_lbf`` or ``thrust_kgf``; other columns ignored). Units become SI.

    A ``str`` holding a newline is text; any other ``str``, and any ``os.PathLike``, is a
    path. ``name`` names the record (default: the file's name, as the CLI names it, or
    ``"<string>"`` for text).

    Raises :class:`RocketError` with the CLI's message, ``name:line: column: message``, and
    the parts as attributes: ``file`` (the name), ``line`` (None when the error is not about
    one line), ``key`` (the column or header field).
    """
    name = _checks.string("name", name)
    if isinstance(path_or_text, os.PathLike):
        return ThrustRecord(_core.ThrustRecord.load(os.fspath(path_or_text), name))
    if not isinstance(path_or_text, str):
        raise TypeError(
            "read_thrust_record takes a path or a record's text, not "
            f"{type(path_or_text).__name__}"
        )
    if "\n" in path_or_text:
        return ThrustRecord(_core.ThrustRecord.parse(path_or_text, name or TEXT_SOURCE))
    return ThrustRecord(_core.ThrustRecord.load(path_or_text, name))


@dataclass(frozen=True)
class MeasuredThrust:
    """One record beside the prediction, aligned at the start of its burn.

    - ``name``, and its figures: ``impulse_n_s``, ``burn_time_s``, ``peak_thrust_n``,
      ``peak_thrust_20ms_n``, ``mean_thrust_n`` (``metrics`` holds them all);
    - ``rms_error_n``: the RMS of measured minus predicted thrust from the common start to
      the later burn's end, N;
    - ``time_s``, ``thrust_n``: its processed curve on the prediction's time axis (its burn
      starting where the prediction's does), to plot over ``ThrustTest.time_s`` and
      ``thrust_n``;
    - ``processed``: the :class:`ProcessedRecord` (its own time since its start).
    """

    name: str
    impulse_n_s: float
    burn_time_s: float
    peak_thrust_n: float
    peak_thrust_20ms_n: float
    mean_thrust_n: float
    rms_error_n: float
    time_s: np.ndarray
    thrust_n: np.ndarray
    metrics: ThrustMetrics
    processed: ProcessedRecord


class ThrustTest:
    """One stage fired on a test stand, and the records beside it.

    - ``time_s``, ``thrust_n``: the predicted curve (time from the release, s; N, what the
      stand's load cell reads), read-only NumPy arrays;
    - the figures, with the keys of ``hydrostage thrust --format json``: ``impulse_n_s``,
      ``burn_time_s``, ``water_phase_s``, ``air_phase_s`` (None for a phase that does not
      end), ``peak_thrust_n``, ``peak_thrust_20ms_n``, ``mean_thrust_n``,
      ``specific_impulse_s`` (impulse per weight of water at g0; None without water),
      ``water_mass_kg``, ``warnings`` (messages), ``stage``, ``model``, ``integrator``,
      ``threshold_n``; ``start_s``: where the predicted burn starts, s;
    - ``measured``: a :class:`MeasuredThrust` per record, in the order given;
    - :meth:`to_dict`: exactly what ``hydrostage thrust --format json`` prints.
    """

    time_s: np.ndarray
    thrust_n: np.ndarray
    measured: List[MeasuredThrust]
    rocket: Rocket

    def __init__(self, rocket: Rocket, raw: Mapping[str, Any]) -> None:
        self.rocket = rocket
        self._summary: Dict[str, Any] = json.loads(raw["summary_json"])
        self.time_s = _frozen(raw["time_s"])
        self.thrust_n = _frozen(raw["thrust_n"])
        self.start_s: float = raw["start_s"]
        self.measured = []
        for entry, d in zip(self._summary.get("measured", []), raw["measured"]):
            processed = _processed(d)
            self.measured.append(
                MeasuredThrust(
                    name=entry["name"],
                    impulse_n_s=entry["impulse_n_s"],
                    burn_time_s=entry["burn_time_s"],
                    peak_thrust_n=entry["peak_thrust_n"],
                    peak_thrust_20ms_n=entry["peak_thrust_20ms_n"],
                    mean_thrust_n=entry["mean_thrust_n"],
                    rms_error_n=entry["rms_error_n"],
                    time_s=_frozen(d["aligned_time_s"]),
                    thrust_n=processed.thrust_n,
                    metrics=processed.metrics,
                    processed=processed,
                )
            )

    def __getattr__(self, name: str) -> Any:
        summary = self.__dict__.get("_summary", {})
        if name in summary and name != "measured":
            return summary[name]
        raise AttributeError(name)

    def to_dict(self) -> Dict[str, Any]:
        """The figures (and a ``measured`` list when there are records) exactly as
        ``hydrostage thrust --format json`` prints them; a copy."""
        return copy.deepcopy(self._summary)

    def __repr__(self) -> str:
        s = self._summary
        return (
            f"ThrustTest({self.rocket.name!r}, stage={s['stage']}, model={s['model']!r}, "
            f"impulse_n_s={s['impulse_n_s']:.3f}, measured={len(self.measured)})"
        )


def _rocket(rocket: Any) -> Rocket:
    if rocket is None:
        return Rocket._wrap(_core.table1())
    if isinstance(rocket, (str, os.PathLike)):
        return Rocket.from_toml(rocket)
    return as_rocket(rocket, "thrust")


def thrust(
    rocket: Union[None, Rocket, Mapping[str, Any], str, "os.PathLike[str]"] = None,
    *,
    stage: int = 1,
    threshold_n: float = THRESHOLD_N,
    start_threshold_n: Optional[float] = None,
    model: str = "refined",
    measured: Sequence[Union[ThrustRecord, str, "os.PathLike[str]"]] = (),
    zero_window_s: float = ZERO_WINDOW_S,
    baseline: str = "none",
    high_pass: Union[None, str, float] = None,
    moving_average_s: float = MOVING_AVERAGE_S,
    **settings: Any,
) -> ThrustTest:
    """Fires ``stage`` (from 1 at the bottom) of ``rocket`` held on a test stand, nozzle down
    and still, as ``hydrostage thrust`` does, and puts ``measured`` records beside it.

    ``rocket``: None for the paper's Table 1 rocket, a :class:`Rocket`, a dict in the rocket
    file's schema, or a rocket file's path (or TOML text). ``model`` is ``"refined"`` by
    default, as for the CLI's ``thrust`` command (the paper's model has no nozzle losses and
    no compressible air phase, which a thrust curve shows): pass ``model="chang-weng"`` for
    the paper's. The other settings (``integrator``, ``dt``, ``t_max``, ``rtol``, ``atol``,
    ``output_interval``: the curve's sample spacing, 0.1 ms by default; ``max_steps``)
    override the rocket's as in :func:`hydrostage.simulate`.

    The burn is where the thrust stands at or above ``threshold_n`` N. Each of ``measured``
    (a :class:`ThrustRecord`, or a path read by :func:`read_thrust_record`) is processed
    with ``zero_window_s``, ``threshold_n``, ``baseline``, ``high_pass`` and
    ``moving_average_s`` (see :meth:`ThrustRecord.process`), its burn started at
    ``start_threshold_n`` when given (a start above a stand's shaking before the release, as
    the CLI's ``--start-threshold``), aligned at its start with the prediction's, and
    compared with it.

    Raises :class:`RocketError` for a stage the rocket lacks, a threshold the thrust never
    reaches, bad settings or a record that cannot be read or processed (naming it), and
    :class:`FlightError` for a test that cannot be completed.
    """
    unknown = sorted(set(settings) - set(_SETTINGS))
    if unknown:
        raise TypeError(
            f"unknown setting {unknown[0]!r}; the settings are model, {', '.join(_SETTINGS)}"
        )
    flown = _rocket(rocket).with_settings(model=model, **settings)
    if isinstance(measured, (str, os.PathLike, ThrustRecord)):
        measured = [measured]
    records = [
        m if isinstance(m, ThrustRecord) else read_thrust_record(m) for m in measured
    ]
    args = _processing_args(zero_window_s, threshold_n, baseline, high_pass, moving_average_s)
    raw = _core.thrust(
        flown._core,
        _checks.integer("stage", stage, 0),
        args[1],
        [r._core for r in records],
        args[0],
        *args[2:],
        start_threshold_n=_checks.optional_number("start_threshold_n", start_threshold_n),
    )
    return ThrustTest(flown, raw)

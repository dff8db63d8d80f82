"""One flight: its summary, its events and every branch's time series."""

from __future__ import annotations

import json
from typing import Any, Dict, Iterator, List, Mapping, Optional, Union

import numpy as np

from . import _core
from ._rocket import Rocket, as_rocket

#: What a stage can be doing, as in ``Branch.stage_phase`` (the library's labels:
#: ``"launch-tube"`` is the firing stage while the rocket slides up its launch tube).
PHASES: tuple = tuple(_core.PHASES)

#: Branch aliases: ``"upper"`` is the body that carries the top stage (the library's
#: ``"main"``: the whole rocket before separation, the upper stage after it); ``"lower"`` is
#: the bottom stage after it was dropped (``"spent-stage-1"``; absent if the stages never
#: parted).
ALIASES: Dict[str, str] = {"upper": "main", "lower": "spent-stage-1"}

#: The body's time series and the stages', as the library names them (``_core.COLUMNS``,
#: ``_core.STAGE_COLUMNS``: the one list the CSV and the web page use too).
_BODY = tuple(_core.COLUMNS)
_STAGES = tuple(f"stage_{c}" for c in _core.STAGE_COLUMNS)


def _pandas():
    try:
        import pandas
    except ImportError as e:  # pragma: no cover - the tests install pandas
        raise ImportError("to_pandas() needs pandas: pip install pandas") from e
    return pandas


class Branch:
    """The time series of one body, SI, one NumPy array per quantity (all of length n).

    Body: ``time_s``, ``height_m`` (above the ground it lands on: the pad is the launcher's
    ``pad_height`` above it), ``velocity_m_s`` and ``acceleration_m_s2`` (up is +),
    ``mass_kg``, ``thrust_n`` (along the body's axis, forward is +), ``drag_n`` (along the
    axis, positive against the motion through the air), ``jet_velocity_m_s`` (relative to the
    rocket), ``mass_flow_kg_s``, ``firing_stage`` (int, from 1 at the bottom); the position
    and velocity in three dimensions: ``x_m`` east and ``y_m`` north of the pad, ``z_m`` up
    (``height_m`` again), ``vx_m_s``, ``vy_m_s``, ``vz_m_s`` (``velocity_m_s`` again).

    Stages, shape ``(n, stage_count)``, column j for stage j + 1, NaN where that stage is not
    part of this body: ``stage_pressure_pa`` (absolute), ``stage_water_volume_m3``,
    ``stage_air_volume_m3``, and ``stage_phase`` (str: one of :data:`PHASES`, ``""`` where
    absent).
    """

    name: str
    stage_count: int
    time_s: np.ndarray
    height_m: np.ndarray
    velocity_m_s: np.ndarray
    acceleration_m_s2: np.ndarray
    mass_kg: np.ndarray
    thrust_n: np.ndarray
    drag_n: np.ndarray
    jet_velocity_m_s: np.ndarray
    mass_flow_kg_s: np.ndarray
    x_m: np.ndarray
    y_m: np.ndarray
    z_m: np.ndarray
    vx_m_s: np.ndarray
    vy_m_s: np.ndarray
    vz_m_s: np.ndarray
    firing_stage: np.ndarray
    stage_pressure_pa: np.ndarray
    stage_water_volume_m3: np.ndarray
    stage_air_volume_m3: np.ndarray
    stage_phase: np.ndarray

    def __init__(self, data: Mapping[str, Any]) -> None:
        self.name = data["name"]
        self.stage_count = data["stage_count"]
        for key in _BODY + _STAGES + ("firing_stage",):
            array = data[key]
            array.flags.writeable = False
            setattr(self, key, array)
        names = np.array(PHASES + ("",))
        self.stage_phase = names[data["stage_phase"]]  # code -1 picks ""
        self.stage_phase.flags.writeable = False

    def __len__(self) -> int:
        return len(self.time_s)

    def to_pandas(self):
        """The branch as a ``pandas.DataFrame``: one row per sample, one column per quantity
        (``stage_{N}_pressure_pa`` etc. for stage N)."""
        pd = _pandas()
        columns: Dict[str, Any] = {k: getattr(self, k) for k in _BODY}
        columns["firing_stage"] = self.firing_stage
        for j in range(self.stage_count):
            for key in _STAGES:
                columns[key.replace("stage_", f"stage_{j + 1}_", 1)] = getattr(self, key)[:, j]
            columns[f"stage_{j + 1}_phase"] = self.stage_phase[:, j]
        return pd.DataFrame(columns)

    def __repr__(self) -> str:
        return f"Branch({self.name!r}, {len(self)} samples)"


class Branches(Mapping[str, Branch]):
    """The flight's branches by name, in the library's order: ``"main"`` first, then
    ``"spent-stage-N"`` for each stage as it was dropped. Iterating gives those names only;
    looking up also takes the aliases of :data:`ALIASES` (``"upper"``, ``"lower"``)."""

    def __init__(self, branches: List[Branch]) -> None:
        self._branches = {b.name: b for b in branches}

    def __getitem__(self, name: str) -> Branch:
        real = ALIASES.get(name, name)
        try:
            return self._branches[real]
        except KeyError:
            known = ", ".join(repr(n) for n in self._branches)
            raise KeyError(
                f"no branch {name!r}; this flight has {known} "
                f"(aliases: 'upper' = 'main', 'lower' = 'spent-stage-1')"
            ) from None

    def __contains__(self, name: object) -> bool:
        return isinstance(name, str) and ALIASES.get(name, name) in self._branches

    def __iter__(self) -> Iterator[str]:
        return iter(self._branches)

    def __len__(self) -> int:
        return len(self._branches)

    def __repr__(self) -> str:
        return f"Branches({list(self._branches)})"


class Flight:
    """A flown flight.

    - ``summary``: a dict, exactly what ``hydrostage simulate --format json`` prints for the
      same rocket and settings (``apogee_m``, ``separation``, ``events`` per branch, ``stats``,
      ``paper`` for the Table 1 rocket, ...). ``max_acceleration_m_s2`` is the instantaneous
      peak and ``max_acceleration_1ms_m_s2`` the largest mean over any 1 ms (what an
      accelerometer reads); ``rail_exit_speed_m_s`` the speed off the launch rail (``None``
      without a rail); ``branches`` holds each branch's figures, those two among them, its
      ``landing_speed_m_s`` and where it landed: ``landing_x_m`` east and ``landing_y_m``
      north of the pad, ``range_m`` from it over the ground and ``bearing_deg`` (clockwise
      from north, 0 on the pad; each ``None`` if the branch did not land);
    - ``events``: every event of every branch in one list of dicts (``branch``, ``kind``,
      ``stage``, ``time_s``, ``height_m``, ``velocity_m_s``, ``x_m``, ``y_m``, ``speed_m_s``,
      and ``pressure_pa`` for a ``LaunchTubeExit`` alone), in branch then time order. The
      kinds: ``LiftOff``, ``LaunchTubeExit``, ``RailExit``, ``WaterDepleted``,
      ``AirDepleted``, ``Separation``, ``Apogee``, ``ParachuteDeployed``, ``ParachuteOpen``
      (``stage``: the stage that carries the parachute), ``Landing``;
    - ``branches``: the time series (:class:`Branches` of :class:`Branch`);
    - ``rocket``: the rocket as flown (its settings included).
    """

    summary: Dict[str, Any]
    events: List[Dict[str, Any]]
    branches: Branches
    rocket: Rocket

    def __init__(self, rocket: Rocket, raw: Mapping[str, Any]) -> None:
        self.rocket = rocket
        self.summary = json.loads(raw["summary_json"])
        self.events = [
            {"branch": group["branch"], **event}
            for group in self.summary["events"]
            for event in group["events"]
        ]
        self.branches = Branches([Branch(b) for b in raw["branches"]])

    @property
    def apogee_m(self) -> float:
        """Apogee of the main body (the upper stage after separation), m."""
        return self.summary["apogee_m"]

    @property
    def max_acceleration_1ms_m_s2(self) -> float:
        """The main body's largest mean upward acceleration over any 1 ms, m/s² (what an
        accelerometer logging at 1 kHz reads; ``summary["max_acceleration_m_s2"]`` is the
        instantaneous peak)."""
        return self.summary["max_acceleration_1ms_m_s2"]

    @property
    def landing_speeds_m_s(self) -> Dict[str, Optional[float]]:
        """Each branch's speed at its landing, m/s, by the library's branch name (``None``
        for a branch that did not land)."""
        return {b["branch"]: b["landing_speed_m_s"] for b in self.summary["branches"]}

    @property
    def warnings(self) -> List[Dict[str, str]]:
        """``{"kind", "message"}`` for each warning (no lift-off, no separation, a parachute
        deployed too fast or while its stage still fires, ...)."""
        return self.summary["warnings"]

    def to_pandas(self):
        """Every branch's samples in one ``pandas.DataFrame`` with a ``branch`` column first
        (the library's names: ``main``, ``spent-stage-N``)."""
        pd = _pandas()
        frames = []
        for b in self.branches.values():
            df = b.to_pandas()
            df.insert(0, "branch", b.name)
            frames.append(df)
        return pd.concat(frames, ignore_index=True)

    def __repr__(self) -> str:
        return (
            f"Flight({self.summary['rocket']!r}, apogee_m={self.apogee_m:.3f}, "
            f"branches={list(self.branches)})"
        )


def simulate(
    rocket: Union[Rocket, Mapping[str, Any]],
    *,
    model: Optional[str] = None,
    integrator: Optional[str] = None,
    dt: Optional[float] = None,
    t_max: Optional[float] = None,
    rtol: Optional[float] = None,
    atol: Optional[float] = None,
    output_interval: Optional[float] = None,
    max_steps: Optional[int] = None,
) -> Flight:
    """Flies ``rocket`` (a :class:`Rocket`, or a dict read as ``Rocket(d)``) and keeps every
    sample, as ``hydrostage simulate``.

    The keywords override the rocket's ``[simulation]`` table as the CLI's options do
    (``None`` keeps the rocket's own): ``model`` ``"chang-weng"`` or ``"refined"``;
    ``integrator`` ``"euler"`` or ``"dopri5"``; ``dt`` fixed step, s; ``t_max`` longest
    flight per branch, s; ``rtol``/``atol`` dopri5's tolerances; ``output_interval`` record a
    sample every this many s; ``max_steps`` step limit.

    The GIL is released while it flies. Raises :class:`RocketError` for invalid settings
    (``TypeError`` for one that is not a number or a name), or for settings that could record
    more than 10 million samples (``t_max / output_interval`` per branch; without
    ``output_interval``, a sample per step), and :class:`FlightError` for a flight that
    cannot be completed (the step limit). A rocket
    that does not lift off or does not separate is a flight with a warning, not an error.
    """
    flown = as_rocket(rocket, "simulate").with_settings(
        model=model,
        integrator=integrator,
        dt=dt,
        t_max=t_max,
        rtol=rtol,
        atol=atol,
        output_interval=output_interval,
        max_steps=max_steps,
    )
    return Flight(flown, _core.simulate(flown._core))

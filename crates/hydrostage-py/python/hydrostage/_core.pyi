"""Type stubs of the native module ``hydrostage._core`` (use the ``hydrostage`` package)."""

from typing import Any, Dict, List, Optional, Sequence, Tuple, Union

import numpy as np

_Variable = Union[str, Tuple[str, str, float]]

TABLE1_TOML: str
#: ``StageSample::LABELS``: a stage sample's phase by its code (``"launch-tube"`` among them).
PHASES: List[str]
COLUMNS: List[str]
STAGE_COLUMNS: List[str]
FIGURES: List[str]
__version__: str

class RocketError(ValueError):
    """Bad input; the message is the CLI's."""

    key: Optional[str]
    file: Optional[str]
    line: Optional[int]
    column: Optional[int]
    value: Optional[float]
    allowed: Optional[str]

class FlightError(RuntimeError):
    """A valid rocket whose flight could not be completed."""

class Rocket:
    """A resolved rocket file (rocket, environment, settings), SI, immutable."""

    @staticmethod
    def parse(text: str, source: str) -> "Rocket": ...
    @staticmethod
    def load(path: str) -> "Rocket": ...
    @staticmethod
    def from_data(data: Any, source: str) -> "Rocket": ...
    def to_toml(self) -> str: ...
    def to_json(self) -> str: ...
    @property
    def name(self) -> str: ...
    @property
    def stage_count(self) -> int: ...
    @property
    def stage_names(self) -> List[str]: ...
    @property
    def model(self) -> str: ...
    @property
    def integrator(self) -> str: ...
    @property
    def is_table1(self) -> bool: ...
    def get(self, path: str) -> float: ...
    def with_values(self, values: Sequence[Tuple[str, float]]) -> "Rocket": ...
    def with_settings(
        self,
        model: Optional[str] = None,
        integrator: Optional[str] = None,
        dt: Optional[float] = None,
        t_max: Optional[float] = None,
        rtol: Optional[float] = None,
        atol: Optional[float] = None,
        output_interval: Optional[float] = None,
        max_steps: Optional[int] = None,
    ) -> "Rocket": ...

def table1() -> Rocket: ...
def simulate(rocket: Rocket) -> Dict[str, Any]:
    """``{"summary_json": str, "branches": [{"name", "stage_count", "<quantity>": ndarray}]}``:
    the summary as ``hydrostage simulate --format json`` prints it (``max_acceleration_1ms_m_s2``,
    each branch's ``landing_speed_m_s``, ``landing_x_m``, ``landing_y_m``, ``range_m``,
    ``bearing_deg``, ``rail_exit_speed_m_s``, the events with ``x_m``, ``y_m``, ``speed_m_s`` and
    ``pressure_pa`` for ``LaunchTubeExit``)."""
def sweep(
    rocket: Rocket,
    axes: Sequence[Tuple[_Variable, Sequence[float]]],
    shard_spec: Union[None, str, Tuple[int, int]] = None,
) -> Dict[str, Any]: ...
def merge_sweep(
    parts: Sequence[Tuple[str, str, Sequence[str], Sequence[int], Sequence[int]]],
) -> List[int]: ...
def merge_monte_carlo(partials: Sequence[str]) -> Dict[str, Any]: ...
def optimize(
    rocket: Rocket,
    variables: Sequence[Tuple[_Variable, float, float]],
    figure_name: str,
    goal_name: str,
    max_iterations: int,
    x_tolerance: float,
    f_tolerance: float,
) -> Dict[str, Any]: ...
def monte_carlo(
    rocket: Rocket,
    uncertain: Sequence[Tuple[_Variable, str, Sequence[float]]],
    samples: int,
    seed: int,
    chunk_size: int,
    percentile_relative_accuracy: float,
    keep_samples: bool,
    shard_spec: Union[None, str, Tuple[int, int]] = None,
) -> Dict[str, Any]: ...

class ThrustRecord:
    """A measured thrust record, validated, SI."""

    @staticmethod
    def parse(text: str, name: str) -> "ThrustRecord": ...
    @staticmethod
    def load(path: str, name: Optional[str] = None) -> "ThrustRecord": ...
    @staticmethod
    def from_arrays(
        name: str,
        time_s: np.ndarray,
        thrust_n: np.ndarray,
        sample_rate_hz: Optional[float] = None,
        water_mass_kg: Optional[float] = None,
        gauge_pressure_pa: Optional[float] = None,
    ) -> "ThrustRecord": ...
    @property
    def name(self) -> str: ...
    @property
    def time_s(self) -> np.ndarray: ...
    @property
    def thrust_n(self) -> np.ndarray: ...
    @property
    def sample_rate_hz(self) -> Optional[float]: ...
    @property
    def water_mass_kg(self) -> Optional[float]: ...
    @property
    def gauge_pressure_pa(self) -> Optional[float]: ...
    def process(
        self,
        zero_window_s: float,
        threshold_n: float,
        baseline: str,
        high_pass: str,
        high_pass_s: Optional[float],
        moving_average_s: float,
    ) -> Dict[str, Any]:
        """The processed curve (``time_s``, ``thrust_n``, ``smoothed_n``, ``aligned_time_s``),
        what the processing used and ``metrics`` (a dict)."""

def thrust(
    rocket: Rocket,
    stage: int,
    threshold_n: float,
    records: Sequence[ThrustRecord],
    zero_window_s: float,
    baseline: str,
    high_pass: str,
    high_pass_s: Optional[float],
    moving_average_s: float,
) -> Dict[str, Any]:
    """``{"summary_json": str, "time_s", "thrust_n": ndarray, "start_s": float, "measured":
    [processed record dict with "rms_error_n"]}``: the summary as ``hydrostage thrust
    --format json`` prints it."""

def fit(
    rocket: Rocket,
    vary: Sequence[Union[str, Tuple[str, float, float]]],
    observed_figures: Sequence[Union[str, Tuple[str, float, float]]],
    records: Sequence[ThrustRecord],
    stage: int,
    threshold_n: float,
    compare: str,
    thrust_sd_n: Optional[float],
    impulse_sd_n_s: Optional[float],
    burn_time_sd_s: Optional[float],
    zero_window_s: float,
    baseline: str,
    high_pass: str,
    high_pass_s: Optional[float],
    moving_average_s: float,
    bootstrap: int,
    seed: int,
    max_iterations: int,
) -> str:
    """The fit as the JSON text ``hydrostage fit --format json`` prints."""

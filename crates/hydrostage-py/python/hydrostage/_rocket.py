"""The rocket: what a rocket file describes, validated, in SI."""

from __future__ import annotations

import json
import math
import os
from typing import Any, Mapping, Optional, Union

from . import _checks, _core
from ._core import RocketError

#: The source name that dict-built rockets carry in error messages.
DICT_SOURCE = "<dict>"
#: The source name of rocket-file text given as a string.
TEXT_SOURCE = "<string>"
#: How deeply dicts and lists may nest in a rocket given as data (the rocket file's schema
#: needs 4 levels: rocket, stage list, stage table, its parachute table). Deeper data is
#: refused before it is converted, so that a deep or cyclic structure cannot exhaust the
#: stack.
MAX_DEPTH = 64


def _error(message: str, key: Optional[str]) -> RocketError:
    e = RocketError(message)
    e.key, e.file, e.line, e.column, e.value, e.allowed = key, DICT_SOURCE, None, None, None, None
    return e


def _depth_error(key: str) -> RocketError:
    return _error(
        f"{DICT_SOURCE}: {key or 'the rocket'}: dicts and lists nest more than {MAX_DEPTH} "
        "levels deep (a rocket file needs 4)",
        key or None,
    )


def _check_depth(value: Any) -> None:
    """Raises if dicts and lists in ``value`` nest more than :data:`MAX_DEPTH` levels deep
    (a cycle among them does too); iterative, so it cannot exhaust the stack itself."""
    stack = [(value, 1, "")]
    while stack:
        v, depth, key = stack.pop()
        if isinstance(v, Mapping):
            children = [(c, f"{key}.{k}" if key else str(k)) for k, c in v.items()]
        elif isinstance(v, (list, tuple)):
            children = [(c, f"{key}.{i + 1}") for i, c in enumerate(v)]
        else:
            continue
        if depth > MAX_DEPTH:
            raise _depth_error(key)
        stack.extend((c, depth + 1, k) for c, k in children)


def _jsonable(value: Any, key: str) -> Any:
    """``value`` as JSON data: dicts, lists, str, bool, int, finite float (NumPy scalars too).
    The caller has bounded its nesting (:func:`_check_depth`)."""
    where = key or "the rocket"
    if isinstance(value, Mapping):
        out = {}
        for k, v in value.items():
            if not isinstance(k, str):
                raise _error(f"{DICT_SOURCE}: {where}: keys must be strings, not {k!r}", key or None)
            out[k] = _jsonable(v, f"{key}.{k}" if key else k)
        return out
    if isinstance(value, (list, tuple)):
        # Numbered from 1, as the rocket file's stages are (`stage.2.pressure`).
        return [_jsonable(v, f"{key}.{i + 1}") for i, v in enumerate(value)]
    if hasattr(value, "item") and hasattr(value, "dtype") and getattr(value, "ndim", 1) == 0:
        value = value.item()  # a NumPy scalar
    if value is None or isinstance(value, (str, bool, int)):
        return value  # None: the rocket file's own message (leave the key out)
    if isinstance(value, float):
        if not math.isfinite(value):
            raise _error(
                f"{DICT_SOURCE}: {key}: {value} is not allowed: expected a finite number",
                key,
            )
        return value
    raise _error(
        f"{DICT_SOURCE}: {where}: a {type(value).__name__} is not a rocket-file value "
        "(expected a number, a string with a unit, a boolean, a list or a dict)",
        key or None,
    )


class Rocket:
    """A rocket, the air it flies in and how it is flown: a resolved rocket file.

    Immutable and validated; every number inside is SI. Build one from a rocket file
    (:meth:`from_toml`), from a dict in the file's schema (``Rocket(d)`` or
    :meth:`from_dict`), from keyword arguments in the same schema, or take
    :func:`hydrostage.presets.table1`:

    >>> Rocket(
    ...     name="2 L soda bottle",
    ...     stage=[{"dry_mass": "120 g", "bottle_volume": "2 L", "water_volume": "700 mL",
    ...             "gauge_pressure": "60 psi", "inner_diameter": "101.4 mm",
    ...             "outer_diameter": "102 mm", "nozzle_diameter": "21.6 mm",
    ...             "drag_coefficient": 0.5}],
    ... )
    Rocket('2 L soda bottle', 1 stage, model='chang-weng', integrator='euler')

    The pad and a launch tube are the ``launcher`` table (``elevation``, ``azimuth``,
    ``rail_length``, ``pad_height``; ``tube_outer_diameter`` or ``tube_outer_area``,
    ``tube_length``, ``gas_volume``; none: a bare vertical pad), the wind the ``environment``
    table's ``wind`` (``speed``, ``direction``, ``reference_height``, ``profile``, ...;
    none: calm) and a stage's parachute its
    ``parachute`` table (``drag_coefficient``, ``diameter`` or ``area``, ``deploy`` one of
    ``"apogee"`` (the default), ``"separation"``, ``"time"`` with ``time``, ``"height"`` with
    ``height``; ``delay``, ``inflation_time``, ``max_deploy_speed``):

    >>> Rocket(
    ...     name="2 L soda bottle on a tube",
    ...     launcher={"tube_outer_diameter": "15 mm", "tube_length": "30 cm"},
    ...     stage=[{"dry_mass": "150 g", "bottle_volume": "2 L", "water_volume": "1 L",
    ...             "gauge_pressure": "60 psi", "inner_diameter": "101.4 mm",
    ...             "outer_diameter": "102 mm", "nozzle_diameter": "21.6 mm",
    ...             "drag_coefficient": 0.5,
    ...             "parachute": {"drag_coefficient": 1.5, "diameter": "45 cm",
    ...                           "delay": "0.5 s"}}],
    ... ).get("launcher.tube_length")
    0.3

    The launcher table also points the rail and raises the pad (``elevation`` and
    ``azimuth``, degrees as a bare number or ``"45 deg"``; ``rail_length``, ``pad_height``),
    and the environment's ``wind`` table sets a wind (``speed``, ``direction`` it blows from,
    ``reference_height``, ``profile`` ``"uniform"``, ``"power"`` with ``exponent`` or
    ``"log"`` with ``roughness_length``): ``Rocket(launcher={"elevation": "45 deg",
    "azimuth": "90 deg"}, environment={"wind": {"speed": "3 m/s", "direction": "270 deg"}},
    stage=[...])``.

    The keys, tables, units (strings like ``"600 mL"``, or plain SI numbers; an angle's plain
    number is in degrees) and error
    messages are exactly the rocket file's (``docs/rocket-file.md``): the dict goes through
    the same reader. Bad input raises :class:`RocketError` naming the key.
    """

    __slots__ = ("_core",)

    def __init__(self, fields: Optional[Mapping[str, Any]] = None, /, **kwargs: Any) -> None:
        if fields is not None and not isinstance(fields, Mapping):
            raise TypeError(
                f"Rocket() takes a dict in the rocket file's schema, not {type(fields).__name__}; "
                "for a rocket file or TOML text use Rocket.from_toml"
            )
        data: dict = dict(fields or {})
        data.update(kwargs)
        _check_depth(data)
        self._core: _core.Rocket = _core.Rocket.from_data(_jsonable(data, ""), DICT_SOURCE)

    @classmethod
    def _wrap(cls, core: _core.Rocket) -> "Rocket":
        r = cls.__new__(cls)
        r._core = core
        return r

    @classmethod
    def from_dict(cls, fields: Mapping[str, Any]) -> "Rocket":
        """A rocket from a dict in the rocket file's schema (as ``Rocket(fields)``)."""
        return cls(fields)

    @classmethod
    def from_toml(
        cls, path_or_text: Union[str, "os.PathLike[str]"], *, source: Optional[str] = None
    ) -> "Rocket":
        """A rocket from a rocket file (a path) or from rocket-file text.

        A ``str`` holding a newline or an ``=`` is text; any other ``str``, and any
        ``os.PathLike``, is a path. ``source`` names text in error messages (default
        ``"<string>"``); a file is named by its path, as the CLI names it.
        """
        if isinstance(path_or_text, os.PathLike):
            return cls._wrap(_core.Rocket.load(os.fspath(path_or_text)))
        if not isinstance(path_or_text, str):
            raise TypeError(
                f"from_toml takes a path or rocket-file text, not {type(path_or_text).__name__}"
            )
        if "\n" in path_or_text or "=" in path_or_text:
            return cls._wrap(_core.Rocket.parse(path_or_text, source or TEXT_SOURCE))
        return cls._wrap(_core.Rocket.load(path_or_text))

    def to_toml(self) -> str:
        """The resolved rocket file: every value in plain SI (what ``hydrostage check`` prints).

        ``Rocket.from_toml(r.to_toml()) == r`` holds bit for bit.
        """
        return self._core.to_toml()

    def to_dict(self) -> dict:
        """The resolved rocket as a dict in the file's schema, SI numbers (``Rocket(d)`` reads it back)."""
        return json.loads(self._core.to_json())

    @property
    def name(self) -> str:
        """The rocket's name."""
        return self._core.name

    @property
    def stage_count(self) -> int:
        """Number of stages (1 is the bottom)."""
        return self._core.stage_count

    @property
    def stage_names(self) -> list:
        """The stages' names, bottom first."""
        return self._core.stage_names

    @property
    def model(self) -> str:
        """The physics model it is flown with: ``"chang-weng"`` or ``"refined"``."""
        return self._core.model

    @property
    def integrator(self) -> str:
        """The integrator: ``"euler"`` (fixed step ``dt``) or ``"dopri5"`` (adaptive)."""
        return self._core.integrator

    @property
    def is_table1(self) -> bool:
        """Whether this is the paper's Table 1 rocket in the paper's air (names aside)."""
        return self._core.is_table1

    def get(self, path: str) -> float:
        """The value at a parameter path, SI: ``r.get("stage.1.water_volume")`` → 0.0006 (m³).

        The launch tube's and the parachutes' paths (``launcher.tube_length``,
        ``stage.2.parachute.area``, ...) raise :class:`RocketError` for a rocket without them,
        as a wind profile's parameter does under another profile. Angles are in radians.
        """
        return self._core.get(path)

    def with_values(self, values: Mapping[str, float]) -> "Rocket":
        """A copy with parameter paths set (SI), validated together::

            r.with_values({"stage.1.bottle_volume": 0.003, "stage.1.water_volume": 0.001})
        """
        if not isinstance(values, Mapping):
            raise TypeError(
                f"with_values takes a dict {{path: value}}, not {type(values).__name__}"
            )
        pairs = []
        for k, v in values.items():
            if not isinstance(k, str):
                raise TypeError(f"with_values: a parameter path is a str, not {k!r}")
            pairs.append((k, _checks.number(k, v)))
        return Rocket._wrap(self._core.with_values(pairs))

    def with_settings(
        self,
        *,
        model: Optional[str] = None,
        integrator: Optional[str] = None,
        dt: Optional[float] = None,
        t_max: Optional[float] = None,
        rtol: Optional[float] = None,
        atol: Optional[float] = None,
        output_interval: Optional[float] = None,
        max_steps: Optional[int] = None,
    ) -> "Rocket":
        """A copy flown differently, as the CLI's options (``--model``, ``--dt`` s, ...).

        ``None`` keeps the rocket's own setting. The settings are checked here, together,
        with the CLI's messages: :class:`RocketError` for a value out of range (``dt`` in
        (0, 1] s, ``t_max`` > 0 s, ...), ``TypeError`` for a value that is not a number
        (bools included) or a name.
        """
        n = _checks.optional_number
        return Rocket._wrap(
            self._core.with_settings(
                _checks.string("model", model),
                _checks.string("integrator", integrator),
                n("simulation.dt", dt),
                n("simulation.t_max", t_max),
                n("simulation.rtol", rtol),
                n("simulation.atol", atol),
                n("simulation.output_interval", output_interval),
                _checks.optional_integer("simulation.max_steps", max_steps, 1),
            )
        )

    def __eq__(self, other: object) -> bool:
        if not isinstance(other, Rocket):
            return NotImplemented
        return self._core == other._core

    __hash__ = None  # type: ignore[assignment]

    def __reduce__(self):
        return (Rocket.from_toml, (self.to_toml(),))

    def __repr__(self) -> str:
        return (
            f"Rocket({self.name!r}, {self.stage_count} stage{'s' if self.stage_count != 1 else ''}, "
            f"model={self.model!r}, integrator={self.integrator!r})"
        )


def as_rocket(rocket: Any, function: str) -> Rocket:
    """``rocket`` as a :class:`Rocket`: a Rocket, or a dict in the rocket file's schema (read
    as ``Rocket(d)``); anything else is a ``TypeError`` naming ``function``'s argument."""
    if isinstance(rocket, Rocket):
        return rocket
    if isinstance(rocket, Mapping):
        return Rocket(rocket)
    raise TypeError(
        f"{function}: rocket must be a hydrostage.Rocket or a dict in the rocket file's schema, "
        f"not {type(rocket).__name__}"
    )

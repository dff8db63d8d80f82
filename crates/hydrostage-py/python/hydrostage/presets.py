"""Ready-made rockets."""

from __future__ import annotations

from . import _core
from ._rocket import Rocket

#: The Table 1 rocket file as shipped (``examples/chang-weng-table1.toml``).
TABLE1_TOML: str = _core.TABLE1_TOML


def table1() -> Rocket:
    """The paper's validation case: Chang & Weng's two-stage rocket of Table 1.

    Stage 1: 0.195 kg dry, 2.5 L bottle, 600 mL water; stage 2: 0.174 kg, 0.6 L, 120 mL;
    both at 810 400 Pa absolute; check valve DP = 3.75 atm. Flown with the paper's model,
    explicit Euler at dt = 0.0005 s. Measured apogee 76.67 ± 0.62 m, the paper's 80.35 m.
    """
    return Rocket._wrap(_core.table1())

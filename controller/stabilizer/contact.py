"""Measured foot contact with hysteresis: the support handover of ``contact_handover``.

A foot is in contact once its measured vertical load ``F_z`` rises above ``F_on`` and stays
in contact until the load falls below ``F_off < F_on``; between the two it keeps its state.
The band rejects the load flicker of a foot that skims the ground at touchdown or drags at
lift-off, so one swing gives one touchdown.

Compiled (``numba``) scalar function: the stabiliser kernel calls it per sample, and it
runs from Python as well. SI units.
"""

from __future__ import annotations

from controller._jit import njit

__all__ = ["in_contact"]


@njit
def in_contact(was: bool, F_z: float, F_on: float, F_off: float) -> bool:
    """The contact state after a sample with load ``F_z`` [N], from the state ``was``.

    Enters contact when ``F_z > F_on`` [N], leaves it when ``F_z < F_off`` [N]; otherwise
    keeps ``was``.
    """
    if was:
        return not F_z < F_off
    return F_z > F_on

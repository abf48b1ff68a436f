"""Phase-dependent nominal inertia (α = 1/M̄) for walking: stance vs swing, one rule.

Why: on a stance leg the foot contact makes a joint drive (part of) the whole body, so the
inertia it really sees is the *stance-constrained* one, hundreds of times the swing value
(nominal model, planned gait: right ankle roll 19 vs 0.10 kg·m², ankle pitch 6.2 vs 0.094,
knee 1.7 vs 0.27). A nominal inertia sized for swing is then a tiny fraction of the true
one, and TDE's increment ``u_k = u_{k-1} + M̄ (ÿ_d - ÿ_k + …)`` acts as a PID with
``P = M̄ K_D/dt``, ``I = M̄ K_p/dt``, ``D = M̄/dt`` instead of the designed error dynamics.

The rule (the same for every joint):

- ``M̄_swing`` (n,): the swing/floating value the caller already uses (sized against the
  coupled TDE condition on the floating-base mass matrix).
- ``M̄_stance`` (n,): for each single-support phase (stance foot welded to the ground, i.e.
  the nominal chain rooted at the stance foot), the stance leg's joints get
  ``ρ · min_q 1/Λ_ii(q)`` (effective inertia, Λ = joint block of the constrained inverse
  mass matrix) and the swing leg keeps ``M̄_swing``; ``ρ`` is the largest value ≤
  ``rho_max`` with ``max_q λ_max(M̄ Λ(q)) ≤ bound`` (``bound`` 1 = half the stability
  limit 2), over the nominal postures of that phase (the planned gait's postures).
- per sample, each joint's M̄ is ``M̄_swing + w_leg (M̄_stance - M̄_swing)`` where ``w_leg``
  is its leg's support weight: 1 in its single stance, 0 in swing, and a linear ramp over
  each double-support interval of the plan's stance flags (0.5 for both legs at the plan's
  first and last samples when both feet are down).

Everything is computed from the nominal model (:class:`plant_fmu.params.ExoParams`, built
with :func:`plant_fmu.model.build_model`) and the plan, never from the running plant.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike, NDArray

from controller.errors import ConfigError
from plant_fmu.params import N_JOINTS, ExoParams

__all__ = [
    "LEG_OF_JOINT",
    "PhaseAlpha",
    "coupling_number",
    "mobility",
    "stance_mbar",
    "support_weights",
]

LEG_OF_JOINT: NDArray[np.intp] = np.array([0] * 5 + [1] * 5, dtype=np.intp)
"""Leg of each joint (Table 1): 0 right (joints 1-5), 1 left (joints 6-10)."""

_FOOT = ("right_foot", "left_foot")


class _NominalModel:
    """Floating-base DART skeleton of the nominal parameters (mass matrix and foot Jacobians)."""

    def __init__(self, params: ExoParams) -> None:
        from plant_fmu.model import build_model
        self.model = build_model(params, base="floating")
        self.skel = self.model.skeleton
        self.idx = np.asarray(self.model.dof_index)
        self.ndof = int(self.skel.getNumDofs())
        self.feet = [self.skel.getBodyNode(name) for name in _FOOT]

    def set_q(self, q: NDArray[np.float64]) -> None:
        pos = np.zeros(self.ndof)
        pos[self.idx] = q
        self.skel.setPositions(pos)


def mobility(model: _NominalModel, q: ArrayLike, feet: Sequence[int],
             points: Sequence[ArrayLike] | None = None) -> NDArray[np.float64]:
    """Joint block of the inverse mass matrix with the feet ``feet`` welded [1/(kg·m²)].

    .. math:: \\Lambda = [M^{-1} - M^{-1}J^T (J M^{-1} J^T)^{-1} J M^{-1}]_{qq}

    with ``J`` the stacked 6-D Jacobians of the welded feet (0 right, 1 left) and ``M`` the
    floating-base mass matrix (armature included). ``feet = ()`` is the free floating base.
    With ``points`` (foot-frame points [m]) each listed foot is only *pinned* at those
    points (3-D linear Jacobians: translation fixed, rotation free), e.g. a sole corner.

    Parameters
    ----------
    model : _NominalModel
    q : (10,) array_like [rad]
    feet : sequence of int
    points : sequence of (3,) array_like, optional

    Returns
    -------
    (10, 10) ndarray [1/(kg·m²)]
    """
    model.set_q(np.asarray(q, dtype=float))
    Minv = np.linalg.inv(np.asarray(model.skel.getMassMatrix()))
    if feet:
        if points is None:
            J = np.vstack([np.asarray(model.skel.getJacobian(model.feet[f])) for f in feet])
        else:
            J = np.vstack([np.asarray(model.skel.getLinearJacobian(
                model.feet[f], np.asarray(p, dtype=float))) for f in feet for p in points])
        A = J @ Minv
        Minv = Minv - A.T @ np.linalg.pinv(A @ J.T, rcond=1e-10) @ A
    idx = model.idx
    return Minv[np.ix_(idx, idx)]


def coupling_number(mbar: ArrayLike, mobilities: Sequence[NDArray[np.float64]]) -> float:
    """``max_q λ_max(diag(M̄) Λ(q))`` [-] (TDE with measured ÿ is stable below 2)."""
    d = np.sqrt(np.asarray(mbar, dtype=float))
    return max(float(np.linalg.eigvalsh(d[:, None] * L * d[None, :]).max())
               for L in mobilities)


def _scaled(rho: float, eff: NDArray[np.float64], mine: NDArray[np.bool_],
            swing: NDArray[np.float64]) -> NDArray[np.float64]:
    """M̄ with the stance leg's joints at max(ρ·eff, swing) [kg·m²]."""
    return np.where(mine, np.maximum(rho * eff, swing), swing)


def stance_mbar(params: ExoParams, postures: dict[int, NDArray[np.float64]],
                mbar_swing: ArrayLike, *, bound: float = 1.0, rho_max: float = 0.5,
                contact: str = "corner") -> tuple[NDArray[np.float64], dict[int, float]]:
    """Stance nominal inertia per joint [kg·m²] from the stance-constrained nominal model.

    Parameters
    ----------
    params : ExoParams
        Nominal model.
    postures : dict
        ``{stance foot (0 right, 1 left): (m, 10) postures [rad]}`` of that single support.
    mbar_swing : (10,) array_like [kg·m²]
        Swing values (kept for the swing leg's joints).
    bound : float
        Required ``max λ_max(M̄ Λ)`` [-] (stability needs < 2).
    rho_max : float
        Largest fraction of the smallest effective stance inertia [-].
    contact : {"corner", "welded"}
        Stance constraint: ``"welded"`` the whole sole fixed (6 constraints);
        ``"corner"`` (default) the foot pinned at one sole corner (3 constraints), each of
        the four corners counted as a posture — the weakest contact a loaded foot has (the
        CoP on a corner), so the result also holds while the foot rolls onto an edge.

    Returns
    -------
    mbar_stance : (10,) ndarray [kg·m²]
        Joint ``i`` takes the value of its own leg's stance phase.
    rho : dict
        The fraction ``ρ`` used per stance foot [-].
    """
    swing = np.asarray(mbar_swing, dtype=float)
    if swing.shape != (N_JOINTS,) or not np.all(swing > 0):
        raise ConfigError("phase_alpha.mbar_swing", "must be 10 positive numbers [kg·m²]")
    if contact not in ("corner", "welded"):
        raise ConfigError("phase_alpha.contact", f"must be 'corner' or 'welded', got {contact!r}")
    model = _NominalModel(params)
    corners = [np.array([x, y, -params.l_fh]) for x in (-params.l_fb, params.l_ff)
               for y in (-0.5 * params.foot_width, 0.5 * params.foot_width)]
    out = swing.copy()
    rhos: dict[int, float] = {}
    for foot, qs in postures.items():
        if contact == "welded":
            L = [mobility(model, q, (foot,)) for q in np.atleast_2d(qs)]
        else:
            L = [mobility(model, q, (foot,), [c]) for q in np.atleast_2d(qs) for c in corners]
        eff = 1.0 / np.max([np.diag(x) for x in L], axis=0)  # min_q 1/Λ_ii [kg·m²]
        mine = LEG_OF_JOINT == foot

        if coupling_number(swing, L) > bound:
            raise ConfigError("phase_alpha.mbar_swing",
                              f"swing values alone exceed the bound {bound} in stance {foot}")
        lo, hi = 0.0, float(rho_max)
        if coupling_number(_scaled(hi, eff, mine, swing), L) <= bound:
            lo = hi
        else:
            for _ in range(40):  # bisection: λ_max grows monotonically with ρ
                mid = 0.5 * (lo + hi)
                lo, hi = (mid, hi) if coupling_number(_scaled(mid, eff, mine, swing), L) <= bound else (lo, mid)
        rhos[foot] = lo
        out[mine] = _scaled(lo, eff, mine, swing)[mine]
    return out, rhos


def support_weights(stance_flags: ArrayLike) -> NDArray[np.float64]:
    """Per-sample support weight of each leg [-], (N, 2): 1 single stance, 0 swing.

    Over each run of double-support samples the weights ramp linearly from the value before
    the run to the value after it (both 0.5 at the plan's ends when both feet are down);
    samples with no foot down weigh 0.
    """
    f = np.asarray(stance_flags, dtype=bool)
    if f.ndim != 2 or f.shape[1] != 2:
        raise ConfigError("phase_alpha.stance_flags", f"must be (N, 2), got {f.shape}")
    n = f.shape[0]
    w = f.astype(float)
    both = f[:, 0] & f[:, 1]
    k = 0
    while k < n:
        if not both[k]:
            k += 1
            continue
        a = k
        while k < n and both[k]:
            k += 1
        b = k  # run is [a, b)
        before = w[a - 1] if a > 0 else np.array([0.5, 0.5])
        after = w[b] if b < n else np.array([0.5, 0.5])
        frac = (np.arange(1, b - a + 1) / (b - a + 1))[:, None]
        w[a:b] = before + (after - before) * frac
    return w


@dataclass(frozen=True, kw_only=True)
class PhaseAlpha:
    """Nominal inertia per sample and joint from the support weights (module docstring).

    Parameters
    ----------
    mbar_swing, mbar_stance : (10,) ndarray [kg·m²]
    weights : (N, 2) ndarray [-]
        :func:`support_weights` of the plan's stance flags.
    """

    mbar_swing: NDArray[np.float64]
    mbar_stance: NDArray[np.float64]
    weights: NDArray[np.float64]

    @classmethod
    def from_plan(cls, plan: object, params: ExoParams, mbar_swing: ArrayLike, *,
                  bound: float = 1.0, rho_max: float = 0.5, posture_step: int = 20,
                  contact: str = "corner") -> PhaseAlpha:
        """Build from a :class:`controller.gait.planner.GaitPlan` and the nominal model.

        The postures of each single support (every ``posture_step``-th sample) size
        :func:`stance_mbar`; the plan's stance flags give the weights.
        """
        flags = np.asarray(plan.stance_flags, dtype=bool)  # type: ignore[attr-defined]
        q = np.asarray(plan.q, dtype=float)  # type: ignore[attr-defined]
        postures = {}
        for foot in (0, 1):
            single = np.flatnonzero(flags[:, foot] & ~flags[:, 1 - foot])
            if single.size:
                postures[foot] = q[single[::posture_step]]
        stance, _ = stance_mbar(params, postures, mbar_swing, bound=bound, rho_max=rho_max,
                                contact=contact)
        return cls(mbar_swing=np.asarray(mbar_swing, dtype=float), mbar_stance=stance,
                   weights=support_weights(flags))

    def mbar(self, k: int) -> NDArray[np.float64]:
        """Nominal inertia of sample ``k`` per joint [kg·m²] (held beyond the plan's ends)."""
        k = min(max(int(k), 0), self.weights.shape[0] - 1)
        w = self.weights[k][LEG_OF_JOINT]
        return self.mbar_swing + w * (self.mbar_stance - self.mbar_swing)

    def alpha(self, k: int) -> NDArray[np.float64]:
        """α = 1/M̄ of sample ``k`` per joint [rad/(s²·N·m)]."""
        return 1.0 / self.mbar(k)

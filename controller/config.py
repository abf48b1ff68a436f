"""Frozen, keyword-only configurations of the three control laws (paper §4).

Every per-joint parameter is a tuple with one entry per joint (index ``j-1`` for the
paper's joint ``j``), named as in the paper. Construction validates everything and raises
:class:`confcheck.ConfigError` naming the key, e.g. ``controller.Kp[3]``.

Units differ between the classic PID and the model-free laws: PID gains act on torque
(``Kp`` [N·m/rad]), the iPID gains act on the error dynamics
:math:`\\ddot e + K_D\\dot e + K_p e + K_I\\int e = 0` (``Kp`` [1/s²]).
:func:`controller.make_controller` derives both from one bandwidth (see
:mod:`controller.tuning`).
"""

from __future__ import annotations

from dataclasses import dataclass

from confcheck.checks import boolean, integer, joint_tuple, number

__all__ = ["TDE_WINDOW_MAX", "ControllerConfig", "PIDConfig", "TDEiPIDConfig", "TDEiPIDESMCConfig"]

_set = object.__setattr__  # a frozen dataclass stores its validated values


@dataclass(frozen=True, kw_only=True)
class PIDConfig:
    """Classic joint PID, :math:`u = K_p e + K_I\\int e\\,dt + K_D\\dot e` (paper's baseline).

    Parameters
    ----------
    dt : float
        Sample period [s]; ``step`` must be called once per period.
    Kp : tuple of float
        Proportional gains [N·m/rad], one per joint.
    Ki : tuple of float
        Integral gains [N·m/(rad·s)].
    Kd : tuple of float
        Derivative gains [N·m·s/rad].
    tau_max : tuple of float
        Symmetric torque limits [N·m] (``inf`` allowed).
    """

    dt: float
    Kp: tuple[float, ...]
    Ki: tuple[float, ...]
    Kd: tuple[float, ...]
    tau_max: tuple[float, ...]

    def __post_init__(self) -> None:
        _set(self, "dt", number("controller.dt", self.dt, lower=0.0, strict=True))
        n = len(joint_tuple("controller.Kp", self.Kp, None, lower=0.0))
        for key in ("Kp", "Ki", "Kd"):
            _set(self, key, joint_tuple(f"controller.{key}", getattr(self, key), n, lower=0.0))
        _set(self, "tau_max", joint_tuple("controller.tau_max", self.tau_max, n, lower=0.0,
                                          strict=True, allow_inf=True))

    @property
    def n_joints(self) -> int:
        """Number of joints."""
        return len(self.Kp)


TDE_WINDOW_MAX = 0.1
"""Longest estimate window ``tde_window`` [s]: an estimate of the present dynamics older than
this is not one (and the window's ring holds one row per sample)."""


@dataclass(frozen=True, kw_only=True)
class TDEiPIDConfig(PIDConfig):
    """TDE-iPID, Eq. (23)-(24), on the ultra-local model :math:`\\ddot y = F + \\alpha u`.

    Parameters
    ----------
    dt, tau_max
        As :class:`PIDConfig`.
    Kp : tuple of float
        Error-dynamics stiffness :math:`K_p` [1/s²].
    Ki : tuple of float
        Error-dynamics integral gain :math:`K_I` [1/s³].
    Kd : tuple of float
        Error-dynamics damping :math:`K_D` [1/s].
    alpha : tuple of float
        Ultra-local model gain α [rad/(s²·N·m)] (> 0); ``1/alpha`` is the nominal inertia
        M̄ [kg·m²]. TDE is stable for ``alpha > 1/(2 min M_ii)`` (:mod:`controller.nominal`).
    eps_steps : int
        Delay ε of the time-delay estimate as a whole number of periods (ε = eps_steps·dt).
    estimate_ddy : bool
        Estimate ÿ by backward differences of ẏ, ``(dy_k - dy_{k-1})/dt``, instead of using
        the measured ``ddy`` (which is then ignored).
    tde_window : float
        Window of the estimate [s] (0 to :data:`TDE_WINDOW_MAX`): the F̂ used is the mean
        of the per-sample estimates of Eq. (23) over the last ``max(1, round(tde_window/dt))``
        samples (a
        moving average; with ``estimate_ddy`` the velocity difference over the window paired
        with the mean torque over it). 0, or anything up to 1.5·dt: one sample, Eq. (23)
        as written.
    """

    alpha: tuple[float, ...]
    eps_steps: int = 1
    estimate_ddy: bool = False
    tde_window: float = 0.0  # [s]

    def __post_init__(self) -> None:
        super().__post_init__()
        _set(self, "alpha", joint_tuple("controller.alpha", self.alpha, self.n_joints,
                                        lower=0.0, strict=True))
        _set(self, "eps_steps", integer("controller.eps_steps", self.eps_steps, lower=1))
        boolean("controller.estimate_ddy", self.estimate_ddy)
        _set(self, "tde_window", number("controller.tde_window", self.tde_window, lower=0.0,
                                        upper=TDE_WINDOW_MAX))

    @property
    def eps(self) -> float:
        """Time delay ε of the estimate [s]."""
        return self.eps_steps * self.dt


@dataclass(frozen=True, kw_only=True)
class TDEiPIDESMCConfig(TDEiPIDConfig):
    """TDE-iPIDESMC, Eq. (26), (29), (31), (33)-(34), (39).

    Parameters
    ----------
    dt, Kp, Ki, Kd, tau_max, alpha, eps_steps, estimate_ddy
        As :class:`TDEiPIDConfig`.
    c : tuple of float
        Sliding-surface slope in :math:`s = c e + \\dot e` [1/s] (> 0).
    E : tuple of float
        Bound on the estimation error, :math:`|e_{est}| \\le E` [rad/s²] (>= 0).
    eta : tuple of float
        Reaching rate η of :math:`s\\dot s \\le -\\eta|s|` [rad/s²] (> 0).
    delta : tuple of float
        Boundary layer Δ of the saturation Eq. (39) [rad/s] (> 0).
    """

    c: tuple[float, ...]
    E: tuple[float, ...]
    eta: tuple[float, ...]
    delta: tuple[float, ...]

    def __post_init__(self) -> None:
        super().__post_init__()
        n = self.n_joints
        for key in ("c", "E", "eta", "delta"):
            _set(self, key, joint_tuple(f"controller.{key}", getattr(self, key), n, lower=0.0,
                                        strict=key != "E"))

    @property
    def K(self) -> tuple[float, ...]:
        """Switching gain K = E + η, Eq. (33) [rad/s²]."""
        return tuple(e + h for e, h in zip(self.E, self.eta, strict=True))


ControllerConfig = PIDConfig | TDEiPIDConfig | TDEiPIDESMCConfig
"""Any of the three configurations."""


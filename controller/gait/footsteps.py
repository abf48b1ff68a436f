"""Terrain, footprints and the step timeline of a plan.

Timeline
--------
``[0, t_rest)`` quiet standing; then swings ``j = 0 .. n-1``, each a step of duration
``T_c`` that starts with double support (``T_start`` for the start gait's weight shift,
``T_d`` otherwise) followed by single support ``T_c - T_d`` during which one foot swings.
The left foot swings first (the paper plans the left leg; the right leg follows delayed by
``T_c``). After the last landing a final double support ``T_stop`` brings the hip over the
feet, then ``t_rest`` of standing.

Footprints (ankle x)
--------------------
Flat: the start half step puts the left foot at ``D_s``, then ``steps`` full steps (each
swing covers ``2 D_s``) put alternate feet at ``2 D_s, 3 D_s, …``, and a closing half step
brings the trailing foot beside the leading one.

Stairs (assumed geometry, shared with the plant): the first riser's front edge at
``x = stair_start``; stair ``i = 1..N`` has its tread top at ``z = i·stair_rise`` for
``stair_start + (i-1)·stair_run <= x < stair_start + i·stair_run``; the top of stair ``N``
extends forward as a landing. Stairs down (``stairs_down``): the same treads with
their tops at ``z = -i·stair_rise`` below the starting floor. Each tread gets one footprint (alternating feet), the sole
centred on the tread; the approach uses equal steps ``<= D_s`` with the last ground
footprint's toe at least ``TOE_GAP`` behind the first riser; a closing half step brings the
trailing foot onto the top tread.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from numpy.typing import ArrayLike, NDArray

from controller.errors import PlanningError
from controller.gait.config import GaitConfig
from plant_fmu.params import ExoParams

__all__ = ["TOE_GAP", "Swing", "Timeline", "build_timeline", "sole_clearance", "terrain_height"]

TOE_GAP = 0.02
"""Minimum distance between a ground footprint's toe and the first riser [m]."""


@dataclass(frozen=True)
class Swing:
    """One step: double support, then one foot swings (times [s], positions [m]).

    Attributes
    ----------
    index : int
        Step number, 0 = the start gait's half step.
    side : str
        Swinging foot, ``"left"`` or ``"right"``; the other foot is the stance foot.
    t_start, t_lift, t_apex, t_land : float [s]
        Step start (double support begins), lift-off, swing apex, touchdown (next step).
    x_from, x_to : float [m]
        Swing ankle x at lift-off and touchdown.
    g_from, g_to : float [m]
        Ground height under the swing foot at lift-off and touchdown.
    x_stance, g_stance : float [m]
        Stance ankle x and its ground height.
    """

    index: int
    side: str
    t_start: float
    t_lift: float
    t_apex: float
    t_land: float
    x_from: float
    x_to: float
    g_from: float
    g_to: float
    x_stance: float
    g_stance: float

    @property
    def stance_sign(self) -> float:
        """+1 if the left foot is the stance foot, −1 for the right [-]."""
        return 1.0 if self.side == "right" else -1.0


@dataclass(frozen=True)
class Timeline:
    """Footsteps and phase times of a whole plan.

    Attributes
    ----------
    swings : tuple of Swing
    t_end : float [s]
        End of the plan (after the final standing).
    t_motion_end : float [s]
        End of the final double support (the hip is at rest afterwards).
    x_final, g_final : float [m]
        Ankle x and ground height of both feet at the end.
    """

    swings: tuple[Swing, ...]
    t_end: float
    t_motion_end: float
    x_final: float
    g_final: float


def terrain_height(config: GaitConfig, x: ArrayLike) -> NDArray[np.float64]:
    """Ground height under ``x`` [m] for the configured terrain (see module docstring)."""
    x = np.asarray(x, dtype=float)
    if config.terrain == "flat":
        return np.zeros_like(x)
    i = np.floor((x - config.stair_start) / config.stair_run) + 1.0
    h = np.clip(i, 0.0, float(config.stair_count)) * config.stair_rise
    return -h if config.terrain == "stairs_down" else h


def _footprints(config: GaitConfig, params: ExoParams) -> list[float]:
    """Ankle x of every swing's touchdown, closing step included [m]."""
    if config.terrain == "flat":
        targets = [(k + 1) * config.D_s for k in range(config.steps + 1)]
        return targets + [targets[-1]]
    run = config.stair_run
    treads = [config.stair_start + (i + 0.5) * run - 0.5 * (params.l_ff - params.l_fb)
              for i in range(config.stair_count)]
    if run < params.foot_length:
        raise PlanningError(f"stair_run {run} m is shorter than the sole "
                            f"({params.foot_length:.3f} m)")
    if config.stair_start < params.l_ff + TOE_GAP:
        raise PlanningError(f"stair_start {config.stair_start} m leaves no room for the feet "
                            f"(needs > {params.l_ff + TOE_GAP:.3f} m)")
    m = max(1, math.ceil(treads[0] / config.D_s - 1e-9))
    while (m - 1) / m * treads[0] + params.l_ff > config.stair_start - TOE_GAP:
        m += 1
    ground = [k * treads[0] / m for k in range(1, m)]
    targets = ground + treads
    return targets + [targets[-1]]


def build_timeline(config: GaitConfig, params: ExoParams) -> Timeline:
    """Footsteps and their times for ``config`` (see the module docstring)."""
    targets = _footprints(config, params)
    pos = {"left": 0.0, "right": 0.0}
    swings = []
    t = config.t_rest
    sw = config.T_c - config.T_d  # single-support duration [s]
    for j, x_to in enumerate(targets):
        side = "left" if j % 2 == 0 else "right"
        other = "right" if side == "left" else "left"
        ds = config.T_start if j == 0 else config.T_d
        t_lift = t + ds
        x_from = pos[side]
        g = terrain_height(config, np.array([x_from, x_to, pos[other]]))
        swings.append(Swing(index=j, side=side, t_start=t, t_lift=t_lift,
                            t_apex=t_lift + (config.T_apex - config.T_d), t_land=t_lift + sw,
                            x_from=x_from, x_to=x_to, g_from=float(g[0]), g_to=float(g[1]),
                            x_stance=pos[other], g_stance=float(g[2])))
        pos[side] = x_to
        t = t_lift + sw
    t_motion_end = t + config.T_stop
    x_final = targets[-1]
    return Timeline(swings=tuple(swings), t_end=t_motion_end + config.t_rest,
                    t_motion_end=t_motion_end, x_final=x_final,
                    g_final=float(terrain_height(config, np.array(x_final))))


def sole_clearance(config: GaitConfig, params: ExoParams, ankle: ArrayLike,
                   n_points: int = 25, pitch: ArrayLike | None = None) -> NDArray[np.float64]:
    """Height of a flat sole above the terrain, minimum along the sole, per sample [m].

    Parameters
    ----------
    ankle : (N, 3) array_like [m]
        Ankle positions of one foot.
    pitch : (N,) array_like [rad], optional
        Toe-down foot pitch (the leg's small roll is neglected here).

    Returns
    -------
    (N,) ndarray [m]
        ``min over the sole of (ankle_z - l_fh - terrain(x))``; 0 on the ground, negative
        if the sole would be inside a stair.
    """
    a = np.asarray(ankle, dtype=float)
    phi = np.zeros(a.shape[0]) if pitch is None else np.asarray(pitch, dtype=float)
    u = np.linspace(-params.l_fb, params.l_ff, n_points)[None, :]
    c, s = np.cos(phi)[:, None], np.sin(phi)[:, None]
    xs = a[:, 0, None] + c * u - s * params.l_fh
    zs = a[:, 2, None] - s * u - c * params.l_fh
    return (zs - terrain_height(config, xs)).min(axis=1)

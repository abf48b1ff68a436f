"""DART model of exoskeleton + wearer built from :class:`~plant_fmu.params.ExoParams` (§2).

The skeleton is a tree rooted at the pelvis (a free joint for the ``floating`` base, a weld
joint for the ``fixed`` base). Each leg is hip roll → hip link → hip pitch → thigh → knee →
shank → ankle pitch → ankle link → ankle roll → foot; the hip and ankle links are light
(:data:`LINK_MASS`) bodies that let two joint axes meet in one point.

Joint axes and signs come from the D-H chain of :mod:`plant_fmu.kinematics`: DART's joint
position equals the paper's θ_i. On the left leg DART's tree and the D-H chain both run from
the pelvis to the foot, so the DART axis is the D-H ``z_i``; on the right leg the D-H chain
runs from the foot up, so the DART axis is ``-z_i`` (child and parent swap).

Actuator reflected inertia (armature)
-------------------------------------
dartpy 6.20 has no rotor-inertia binding, so armature ``J_i`` is modelled as added link
inertia: ``J_i · a_i a_iᵀ`` (``a_i`` the joint axis) is added to the rotational inertia,
about its centre of mass, of the DART child body of joint ``i`` (the body on the foot side).
The joint-space inertia ``M_ii`` grows by exactly ``J_i``; unlike a true armature the added
inertia also couples to the other joints and the base through the child body's rotation
(the mass and the centre of mass are unchanged).

Terrain: a flat ground box whose top is ``z = 0``, or the flat ground plus ``stair_count``
steps of ``stair_rise`` × ``stair_run`` starting at ``x = stair_start`` (the last step is a
landing :data:`LANDING_LENGTH` long). Collision shapes: feet are boxes of the sole's size;
pelvis, thighs and shanks have boxes too, so a fall lands on the ground.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import dartpy as dart
import numpy as np
from numpy.typing import NDArray

from plant_fmu.errors import ParameterError
from plant_fmu.kinematics import R_WORLD_FRAME0, chain_transforms
from plant_fmu.params import N_JOINTS, STAIR_START, ExoParams

__all__ = [
    "BASES",
    "GRAVITY",
    "LANDING_LENGTH",
    "LINK_MASS",
    "TERRAINS",
    "ExoModel",
    "TerrainSpec",
    "build_model",
    "joint_axes_world",
]

GRAVITY = 9.81
"""Gravitational acceleration [m/s²] (along -z)."""
LINK_MASS = 0.01
"""Mass of each light hip/ankle link between two joints of one point [kg]."""
_LINK_INERTIA = 1e-5  # [kg·m²] principal moments of a light link
LANDING_LENGTH = 1.0
"""Length of the landing after the last stair [m]."""
_GROUND_SIZE = (20.0, 6.0, 0.2)  # [m] ground box (top face at z = 0)
_STAIR_WIDTH = 3.0  # [m]
BASES = ("floating", "fixed")
TERRAINS = ("flat", "stairs", "stairs_down")

# DART tree order; each entry: (paper joint, child body, parent body, child origin key)
_RIGHT = ((5, "right_hip_link", "pelvis"), (4, "right_thigh", "right_hip_link"),
          (3, "right_shank", "right_thigh"), (2, "right_ankle_link", "right_shank"),
          (1, "right_foot", "right_ankle_link"))
_LEFT = ((6, "left_hip_link", "pelvis"), (7, "left_thigh", "left_hip_link"),
         (8, "left_shank", "left_thigh"), (9, "left_ankle_link", "left_shank"),
         (10, "left_foot", "left_ankle_link"))


@dataclass(frozen=True, kw_only=True)
class TerrainSpec:
    """Terrain under the exoskeleton.

    Parameters
    ----------
    kind : str
        ``"flat"``, ``"stairs"`` (up) or ``"stairs_down"``: the walk starts on a platform at
        z = 0 whose edge is at ``stair_start``; tread ``i = 1..N`` has its top at
        ``-i·stair_rise`` and the last one continues as the ground.
    stair_count : int
        Number of steps (stairs only).
    stair_rise : float
        Height of one step [m].
    stair_run : float
        Depth of one step [m].
    stair_start : float
        x of the first step's front edge [m].
    """

    kind: str = "flat"
    stair_count: int = 4
    stair_rise: float = 0.10  # [m]
    stair_run: float = 0.30  # [m]
    stair_start: float = STAIR_START  # [m]

    def __post_init__(self) -> None:
        if self.kind not in TERRAINS:
            raise ParameterError("terrain", self.kind, f"must be one of {TERRAINS}")
        if self.kind == "flat":
            return
        if isinstance(self.stair_count, bool) or not isinstance(self.stair_count, int) \
                or self.stair_count < 1:
            raise ParameterError("stair_count", self.stair_count, "must be an integer >= 1")
        for name in ("stair_rise", "stair_run"):
            v = getattr(self, name)
            if not (isinstance(v, (int, float)) and math.isfinite(v) and v > 0.0):
                raise ParameterError(name, v, "must be a finite number > 0")
        if not (isinstance(self.stair_start, (int, float)) and math.isfinite(self.stair_start)):
            raise ParameterError("stair_start", self.stair_start, "must be finite")

    def height_at(self, x: float) -> float:
        """Terrain height at world ``x`` [m] (the top of the step there)."""
        if self.kind == "flat" or x < self.stair_start:
            return 0.0
        k = int((x - self.stair_start) // self.stair_run) + 1
        h = min(k, self.stair_count) * self.stair_rise
        return -h if self.kind == "stairs_down" else h

    def ground_height(self) -> float:
        """Top of the ground box [m]: 0, or ``-N·stair_rise`` below stairs going down."""
        return -self.stair_count * self.stair_rise if self.kind == "stairs_down" else 0.0

    def step_boxes(self) -> list[tuple[NDArray[np.float64], NDArray[np.float64]]]:
        """Boxes of the stairs as (size, centre) pairs [m], first step first."""
        out = []
        if self.kind == "stairs_down":  # platform, then treads down to the ground
            n, rise, run = self.stair_count, self.stair_rise, self.stair_run
            x_back = -5.0
            for k in range(n):
                x0 = x_back if k == 0 else self.stair_start + (k - 1) * run
                x1 = self.stair_start + k * run
                h = (n - k) * rise
                out.append((np.array([x1 - x0, _STAIR_WIDTH, h]),
                            np.array([0.5 * (x0 + x1), 0.0, -n * rise + h / 2])))
            return out
        for k in range(1, self.stair_count + 1 if self.kind == "stairs" else 1):
            run = self.stair_run if k < self.stair_count else LANDING_LENGTH
            x0 = self.stair_start + (k - 1) * self.stair_run
            h = k * self.stair_rise
            out.append((np.array([run, _STAIR_WIDTH, h]), np.array([x0 + run / 2, 0.0, h / 2])))
        return out


@dataclass(eq=False)
class ExoModel:
    """The built DART world and handles into it (created by :func:`build_model`).

    Attributes
    ----------
    world : dartpy.simulation.World
    skeleton : dartpy.dynamics.Skeleton
        The exoskeleton + wearer.
    terrain_skeleton : dartpy.dynamics.Skeleton
        Ground (and stairs), welded to the world.
    bodies : dict of str to dartpy.dynamics.BodyNode
        Every body of :attr:`skeleton` by name.
    dof_index : (10,) ndarray of int
        DART generalised-coordinate index of paper joint ``i`` at position ``i-1``.
    n_base : int
        Number of base DOF in front of the joints (6 floating, 0 fixed).
    terrain : TerrainSpec
    """

    world: dart.simulation.World
    skeleton: dart.dynamics.Skeleton
    terrain_skeleton: dart.dynamics.Skeleton
    bodies: dict[str, dart.dynamics.BodyNode]
    dof_index: NDArray[np.intp]
    n_base: int
    terrain: TerrainSpec


def joint_axes_world(params: ExoParams) -> NDArray[np.float64]:
    """D-H joint axes ``z_i`` in world axes at the zero posture, (10, 3) [-].

    Taken from :func:`plant_fmu.kinematics.chain_transforms` (Table 1), so the DART model
    and the D-H chain cannot disagree on signs.
    """
    T0 = chain_transforms(params, np.zeros(N_JOINTS))
    return (R_WORLD_FRAME0 @ T0[1:, :3, 2, None])[..., 0]


def _child_origins(params: ExoParams) -> dict[str, NDArray[np.float64]]:
    """Origin of each child body in its parent's frame [m] (frames aligned at q = 0)."""
    half = params.l_1 / 2.0
    out: dict[str, NDArray[np.float64]] = {}
    for side, y in (("right", -half), ("left", half)):
        out[f"{side}_hip_link"] = np.array([0.0, y, 0.0])
        out[f"{side}_thigh"] = np.zeros(3)
        out[f"{side}_shank"] = np.array([0.0, 0.0, -params.l_2])
        out[f"{side}_ankle_link"] = np.array([0.0, 0.0, -params.l_3])
        out[f"{side}_foot"] = np.zeros(3)
    return out


def _inertia(mass: float, com: NDArray[np.float64],
             moments: NDArray[np.float64]) -> dart.dynamics.Inertia:
    return dart.dynamics.Inertia(mass, com, moments)


def _add_box(body: dart.dynamics.BodyNode, size: NDArray[np.float64],
             centre: NDArray[np.float64], friction: float) -> None:
    shape = dart.dynamics.BoxShape(np.asarray(size, dtype=float))
    node = body.createShapeNode(shape)
    node.createVisualAspect()
    node.createCollisionAspect()
    node.createDynamicsAspect().setFrictionCoeff(friction)
    tf = dart.math.Isometry3()
    tf.set_translation(np.asarray(centre, dtype=float))
    node.setRelativeTransform(tf)


def _collision_boxes(params: ExoParams, name: str) -> tuple[NDArray[np.float64],
                                                            NDArray[np.float64]] | None:
    """Collision box (size, centre in body frame) [m] of a body, or None for light links."""
    depth = 0.12  # [m] fore-aft size of limb boxes
    if name == "pelvis":
        return np.array([0.20, params.l_1 + 0.12, 0.20]), np.array([0.0, 0.0, 0.10])
    if name.endswith("thigh"):
        return (np.array([depth, 0.12, 0.8 * params.l_2]),
                np.array([0.0, 0.0, -0.5 * params.l_2]))
    if name.endswith("shank"):
        return (np.array([0.10, 0.10, 0.7 * params.l_3]),
                np.array([0.0, 0.0, -0.5 * params.l_3]))
    if name.endswith("foot"):
        return (np.array([params.foot_length, params.foot_width, params.l_fh]),
                np.array([(params.l_ff - params.l_fb) / 2.0, 0.0, -params.l_fh / 2.0]))
    return None


def _segment_inertia(params: ExoParams, name: str) -> tuple[float, NDArray[np.float64],
                                                            NDArray[np.float64]]:
    seg = {s.name: s for s in params.segments()}.get(name)
    if seg is None:  # light link
        return LINK_MASS, np.zeros(3), np.eye(3) * _LINK_INERTIA
    return seg.mass, np.array(seg.com), np.diag(seg.inertia)


def _build_terrain(terrain: TerrainSpec, friction: float) -> dart.dynamics.Skeleton:
    ground = dart.dynamics.Skeleton("terrain")
    _, body = ground.createWeldJointAndBodyNodePair()
    body.setName("ground")
    size = np.array(_GROUND_SIZE)
    z_top = terrain.ground_height()
    _add_box(body, size, np.array([size[0] / 2 - 5.0, 0.0, z_top - size[2] / 2]), friction)
    for k, (sz, c) in enumerate(terrain.step_boxes(), start=1):
        weld, step = ground.createWeldJointAndBodyNodePair(body)
        weld.setName(f"stair_{k}_weld")
        step.setName(f"stair_{k}")
        _add_box(step, sz, c, friction)
    return ground


def build_model(params: ExoParams, *, base: str = "floating",
                terrain: TerrainSpec | None = None, dart_step: float = 1e-3) -> ExoModel:
    """Build the DART world of exoskeleton + wearer on its terrain.

    Parameters
    ----------
    params : ExoParams
        Physical parameters (masses, lengths, armature, limits, friction).
    base : str
        ``"floating"`` (free joint at the pelvis) or ``"fixed"`` (pelvis welded to the world).
    terrain : TerrainSpec, optional
        Flat ground by default.
    dart_step : float
        DART's time step [s], > 0.

    Returns
    -------
    ExoModel
        The skeleton is at the zero posture with the pelvis at the world origin; placing
        it is :class:`plant_fmu.plant.ExoPlant`'s job.

    Raises
    ------
    ParameterError
        Bad ``base`` or ``dart_step`` (or a bad terrain).
    """
    if base not in BASES:
        raise ParameterError("base", base, f"must be one of {BASES}")
    if not (isinstance(dart_step, (int, float)) and math.isfinite(dart_step)
            and 0.0 < dart_step <= 0.1):
        raise ParameterError("dart_step", dart_step, "must be a time step in (0, 0.1] s")
    terrain = terrain if terrain is not None else TerrainSpec()
    friction = params.friction

    skel = dart.dynamics.Skeleton("exoskeleton")
    if base == "floating":
        joint, pelvis = skel.createFreeJointAndBodyNodePair()
    else:
        joint, pelvis = skel.createWeldJointAndBodyNodePair()
    joint.setName("base")
    pelvis.setName("pelvis")
    bodies = {"pelvis": pelvis}

    axes = joint_axes_world(params)
    origins = _child_origins(params)
    dof_of_joint: dict[int, int] = {}
    for chain, sign in ((_RIGHT, -1.0), (_LEFT, 1.0)):
        for j, child, parent in chain:
            props = dart.dynamics.RevoluteJointProperties()
            props.mName = f"joint_{j}"
            props.mAxis = sign * axes[j - 1]
            tf = dart.math.Isometry3()
            tf.set_translation(origins[child])
            props.mT_ParentBodyToJoint = tf
            rj, body = skel.createRevoluteJointAndBodyNodePair(bodies[parent], props)
            body.setName(child)
            rj.setPositionLowerLimit(0, params.q_min[j - 1])
            rj.setPositionUpperLimit(0, params.q_max[j - 1])
            rj.setLimitEnforcement(True)
            rj.setForceLowerLimit(0, -params.tau_max[j - 1])  # actuator saturation [N·m]
            rj.setForceUpperLimit(0, params.tau_max[j - 1])
            rj.setActuatorType(dart.dynamics.ActuatorType.FORCE)
            bodies[child] = body
            dof_of_joint[j] = rj.getIndexInSkeleton(0)

    for name, body in bodies.items():
        mass, com, moments = _segment_inertia(params, name)
        for j, child, _ in _RIGHT + _LEFT:
            if child == name:  # armature on the joint's child body, about its axis
                a = axes[j - 1]
                moments = moments + params.armature[j - 1] * np.outer(a, a)
        body.setInertia(_inertia(mass, com, moments))
        box = _collision_boxes(params, name)
        if box is not None:
            _add_box(body, box[0], box[1], friction)

    skel.disableSelfCollisionCheck()
    world = dart.simulation.World("exocosim")
    world.setGravity(np.array([0.0, 0.0, -GRAVITY]))
    world.setTimeStep(float(dart_step))
    world.getConstraintSolver().setCollisionDetector(
        dart.collision.DARTCollisionDetector())
    if hasattr(world, "getDeactivationOptions"):
        opts = world.getDeactivationOptions()
        opts.mEnabled = False
        world.setDeactivationOptions(opts)
    terrain_skel = _build_terrain(terrain, friction)
    world.addSkeleton(terrain_skel)
    world.addSkeleton(skel)
    n_base = 6 if base == "floating" else 0
    dof_index = np.array([dof_of_joint[j] for j in range(1, N_JOINTS + 1)], dtype=np.intp)
    return ExoModel(world=world, skeleton=skel, terrain_skeleton=terrain_skel, bodies=bodies,
                    dof_index=dof_index, n_base=n_base, terrain=terrain)

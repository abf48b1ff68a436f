"""The plant's own shapes, posed from recorded outputs: kinematics only, no physics.

A run records the pelvis pose (``pelvis_pos``, ``pelvis_rpy``) and the joint angles ``q``;
together they are the skeleton's generalised positions. :func:`replay` builds the same DART
model the FMU built from the same parameter values (:func:`plant_fmu.fmu_variables.
parameter_values`), sets the joint angles frame by frame, reads every body's pose relative
to the pelvis back from DART and places it at the recorded pelvis pose, so a report draws
the plant's collision shapes (boxes) with the plant's kinematics instead of a second
drawing model.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass
from typing import Any

import dartpy as dart
import numpy as np
from numpy.typing import ArrayLike, NDArray

from plant_fmu.errors import ParameterError
from plant_fmu.fmu_variables import exo_params, parameter_values
from plant_fmu.model import ExoModel, TerrainSpec, build_model
from plant_fmu.params import N_JOINTS

__all__ = ["Box", "Replay", "replay", "rpy_matrix"]


@dataclass(frozen=True)
class Box:
    """One box shape of the model.

    Attributes
    ----------
    body : str
        Body the box is attached to (``"ground"``, ``"stair_k"`` for the terrain).
    size : (3,) ndarray [m]
        Full edge lengths along the box's own x, y, z.
    offset : (4, 4) ndarray
        Pose of the box centre in its body's frame (terrain: in the world) [m].
    """

    body: str
    size: NDArray[np.float64]
    offset: NDArray[np.float64]


@dataclass(frozen=True)
class Replay:
    """Shapes and per-frame body poses of a replayed run.

    Attributes
    ----------
    bodies : tuple of str
        The exoskeleton's bodies that carry shapes, in :attr:`poses` order.
    boxes : tuple of Box
        Their boxes (``box.body`` in :attr:`bodies`).
    terrain : tuple of Box
        Ground and stairs, ``offset`` in world coordinates.
    poses : (N, len(bodies), 4, 4) ndarray
        World transform of each body at each frame [m].
    """

    bodies: tuple[str, ...]
    boxes: tuple[Box, ...]
    terrain: tuple[Box, ...]
    poses: NDArray[np.float64]


def rpy_matrix(rpy: ArrayLike) -> NDArray[np.float64]:
    """Rotation ``R = Rz(yaw) Ry(pitch) Rx(roll)`` (3, 3) of ``rpy`` [rad] (the plant's
    ``pelvis_rpy`` convention)."""
    r, p, y = (float(v) for v in np.asarray(rpy, dtype=float))
    cr, sr, cp, sp, cy, sy = np.cos(r), np.sin(r), np.cos(p), np.sin(p), np.cos(y), np.sin(y)
    return np.array([[cy * cp, cy * sp * sr - sy * cr, cy * sp * cr + sy * sr],
                     [sy * cp, sy * sp * sr + cy * cr, sy * sp * cr - cy * sr],
                     [-sp, cp * sr, cp * cr]])


def _boxes(body: dart.dynamics.BodyNode) -> list[Box]:
    out = []
    for k in range(body.getNumShapeNodes()):
        node = body.getShapeNode(k)
        shape = node.getShape()
        if not isinstance(shape, dart.dynamics.BoxShape):
            raise ParameterError("shape", type(shape).__name__,
                                 f"of body {body.getName()!r}: only boxes are replayed")
        out.append(Box(body=body.getName(), size=np.array(shape.getSize(), dtype=float),
                       offset=node.getRelativeTransform().matrix()))
    return out


def _terrain(model: ExoModel) -> tuple[Box, ...]:
    out = []
    skel = model.terrain_skeleton
    for i in range(skel.getNumBodyNodes()):
        body = skel.getBodyNode(i)
        for box in _boxes(body):
            world = body.getWorldTransform().matrix() @ box.offset
            out.append(Box(body=box.body, size=box.size, offset=world))
    return tuple(out)


def replay(parameters: Mapping[str, Any] | None, pelvis_pos: ArrayLike, pelvis_rpy: ArrayLike,
           q: ArrayLike) -> Replay:
    """Pose the plant's model at each recorded frame.

    Parameters
    ----------
    parameters : mapping or None
        The FMU parameter values the run set (missing ones: the FMU's start values).
    pelvis_pos : (N, 3) array_like [m]
    pelvis_rpy : (N, 3) array_like [rad]
    q : (N, 10) array_like [rad]
        The recorded outputs of the same names, one row per frame.

    Returns
    -------
    Replay

    Raises
    ------
    ParameterError
        A bad parameter value, or arrays of the wrong shape.
    """
    r = parameter_values(parameters)
    spec = TerrainSpec(kind=r["terrain"], stair_count=r["stair_count"],
                       stair_rise=r["stair_rise"], stair_run=r["stair_run"],
                       stair_start=r["stair_start"])
    model = build_model(exo_params(r), base=r["base"], terrain=spec)
    pos = np.asarray(pelvis_pos, dtype=float)
    rpy = np.asarray(pelvis_rpy, dtype=float)
    qq = np.asarray(q, dtype=float)
    n = len(pos)
    if pos.shape != (n, 3) or rpy.shape != (n, 3) or qq.shape != (n, N_JOINTS):
        raise ParameterError("frames", (pos.shape, rpy.shape, qq.shape),
                             f"need (N, 3), (N, 3) and (N, {N_JOINTS}) arrays")
    skel = model.skeleton
    bodies = tuple(name for name, b in model.bodies.items() if b.getNumShapeNodes())
    nodes = [model.bodies[name] for name in bodies]
    boxes = tuple(b for node in nodes for b in _boxes(node))
    # the pelvis at the world origin, so that DART's transforms are relative to the pelvis;
    # the recorded pelvis pose is applied here (a FreeJoint's exponential coordinates would
    # round-trip the rotation through a log map, about 1e-11 off for small angles)
    if not model.n_base:
        skel.getJoint(0).setTransformFromParentBodyNode(dart.math.Isometry3.Identity())
    positions = np.zeros(skel.getNumDofs())
    poses = np.empty((n, len(bodies), 4, 4))
    pelvis = np.eye(4)
    for k in range(n):
        positions[model.dof_index] = qq[k]
        skel.setPositions(positions)
        pelvis[:3, :3] = rpy_matrix(rpy[k])
        pelvis[:3, 3] = pos[k]
        for j, node in enumerate(nodes):
            poses[k, j] = pelvis @ node.getWorldTransform().matrix()
    return Replay(bodies=bodies, boxes=boxes, terrain=_terrain(model), poses=poses)

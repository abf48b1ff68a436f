"""The exoskeleton plant as a plain Python class over a DART world (paper §2, no FMI here).

:class:`ExoPlant` owns the DART world built by :func:`plant_fmu.model.build_model`: reset to
an initial posture, set the 10 joint torques and an optional world-frame force on the
pelvis, advance by any step ``h`` (exact sub-stepping of DART's step), read the outputs
(:mod:`plant_fmu.outputs`), save and restore the full state.

Placement at reset: the right foot is laid flat (its axes = world axes), the ankle midpoint
goes to ``position`` (x, y), and the skeleton is lowered until the lowest sole corner of both
feet touches the terrain height under that midpoint (on stairs: the step there). With the
``fixed`` base the pelvis is welded :data:`FIXED_BASE_CLEARANCE` higher, so the feet hang
free.

Sub-stepping: ``advance(h)`` makes ``floor(h/dt)`` DART steps of ``dt`` and one step of the
remainder ``r``; a remainder shorter than :data:`MIN_DART_STEP` (a float sliver such as
1e-14 s, where an impulse-based contact step would be meaningless) only integrates the
positions with the current velocities. Time is advanced by exactly ``h``.
"""

from __future__ import annotations

import math
import operator
from collections.abc import Sequence

import dartpy as dart
import numpy as np
from numpy.typing import ArrayLike, NDArray

from plant_fmu.actuators import ActuatorParams
from plant_fmu.contacts import foot_loads
from plant_fmu.drive import Drive, Sensors
from plant_fmu.errors import DivergenceError, ParameterError
from plant_fmu.model import GRAVITY, ExoModel, TerrainSpec, build_model
from plant_fmu.outputs import N_REAL_OUTPUTS, REAL_SLICES, PlantOutputs
from plant_fmu.params import N_JOINTS, STAIR_START, ExoParams
from plant_fmu.placement import pelvis_placement, pose_xyz_rpy
from plant_fmu.state import PlantState

__all__ = [
    "CONTACT_FORCE_MIN",
    "FALL_HEIGHT",
    "FIXED_BASE_CLEARANCE",
    "MIN_DART_STEP",
    "VELOCITY_LIMIT",
    "ExoPlant",
]

FIXED_BASE_CLEARANCE = 0.10
"""Height of the soles above the terrain with the fixed base [m]."""
MIN_DART_STEP = 1e-7
"""Shortest remainder integrated by a DART step; shorter ones are integrated kinematically [s]."""
CONTACT_FORCE_MIN = 1.0
"""Vertical force above which a foot counts as in contact [N]."""
FALL_HEIGHT = 0.45
"""``fallen`` when the pelvis is lower than this above the terrain [m]."""
VELOCITY_LIMIT = 200.0
"""Generalised velocity beyond which the state counts as diverged [rad/s] or [m/s]."""



_S = REAL_SLICES
_I_FZR, _I_FZL = _S["F_z_right"].start, _S["F_z_left"].start
# the outputs a sensor measures (the rest are exact)
_MEASURED = np.r_[tuple(np.arange(_S[n].start, _S[n].stop) for n in (
    "q", "dq", "ddq", "pelvis_rpy", "F_z_right", "F_z_left", "cop_right", "cop_left", "zmp",
    "pelvis_omega"))]


class ExoPlant:
    """Exoskeleton + wearer on DART: torques in, joint/pelvis/contact outputs out.

    Parameters
    ----------
    params : ExoParams, optional
        Physical parameters; ``ExoParams()`` by default.
    base : str
        ``"floating"`` (walks on its feet) or ``"fixed"`` (pelvis welded, feet hanging).
    terrain : str
        ``"flat"``, ``"stairs"`` or ``"stairs_down"``.
    stair_count : int
        Number of steps (stairs).
    stair_rise, stair_run : float
        Step height and depth [m] (stairs).
    stair_start : float
        x of the first step's front edge [m] (stairs).
    dart_step : float
        DART time step [s].
    actuators : ActuatorParams, optional
        Actuator and sensor figures (:mod:`plant_fmu.actuators`); the ideal joint by
        default (exact torque source, exact sensing: the plant as before, bit for bit).

    Raises
    ------
    ParameterError
        A bad parameter, named in the message.
    """

    def __init__(self, params: ExoParams | None = None, *, base: str = "floating",
                 terrain: str = "flat", stair_count: int = 4, stair_rise: float = 0.10,
                 stair_run: float = 0.30, stair_start: float = STAIR_START,
                 dart_step: float = 1e-3, actuators: ActuatorParams | None = None) -> None:
        self.params = params if params is not None else ExoParams()
        self.actuators = actuators if actuators is not None else ActuatorParams()
        spec = TerrainSpec(kind=terrain, stair_count=stair_count, stair_rise=stair_rise,
                           stair_run=stair_run, stair_start=stair_start)
        self.base = base
        self.model: ExoModel = build_model(self.params, base=base, terrain=spec,
                                           dart_step=dart_step)
        m = self.model
        self._world, self._skel = m.world, m.skeleton
        self._idx = m.dof_index
        self._dt = float(dart_step)
        self._pelvis = m.bodies["pelvis"]
        self._feet = (m.bodies["right_foot"], m.bodies["left_foot"])
        self._limbs = tuple(m.bodies[n] for n in ("pelvis", "right_thigh", "right_shank",
                                                  "left_thigh", "left_shank"))
        self._joint_of_dof = {int(d): j + 1 for j, d in enumerate(self._idx)}
        act = self.actuators
        for j, d in enumerate(self._idx.tolist()):  # joint friction: DART's own models
            dof = self._skel.getDof(d)
            if act.joint_damping[j]:
                dof.setDampingCoefficient(act.joint_damping[j])
            if act.coulomb_friction[j]:
                dof.setCoulombFriction(act.coulomb_friction[j])
        self._drive = (None if act.drive_ideal
                       else Drive(act, self.params.tau_max, float(dart_step)))
        self._sensors: Sensors | None = None
        self._y_meas: NDArray[np.float64] | None = None  # last measured outputs
        self._u = np.zeros(N_JOINTS)  # torque command held, joint order [N·m]
        self._cmd_drive = np.zeros(self._skel.getNumDofs())  # the drive's torques, DART order
        self._tau_max = np.array(self.params.tau_max)
        self._cmd = np.zeros(self._skel.getNumDofs())
        self._f_ext = np.zeros(3)
        self._has_f_ext = False
        self._zero3 = np.zeros(3)
        self._y = np.zeros(N_REAL_OUTPUTS)
        self._flags = np.zeros(3, dtype=bool)
        self._contact_sign = 0.0  # +1/-1: sign of contact.force on the exoskeleton
        p = self.params
        self._sole_c = np.array([(p.l_ff - p.l_fb) / 2.0, 0.0, -p.l_fh / 2.0])
        self._sole_h = np.array([p.foot_length / 2.0, p.foot_width / 2.0, p.l_fh / 2.0])
        self._sole_c3 = tuple(self._sole_c.tolist())
        self._sole_h3 = tuple(self._sole_h.tolist())
        self._pelvis_pose: list[list[float]] | None = None  # cached when welded
        self._n_base = m.n_base
        nb = m.n_base
        self._cmd_slices = self._idx.tolist() == list(range(nb + 4, nb - 1, -1)) + list(
            range(nb + 5, nb + 10))
        self._limb_contact = False
        # joint-order view of a DOF-order list, e.g. q = self._joint_order(pos.tolist())
        self._joint_order = operator.itemgetter(*self._idx.tolist())
        self._flat = spec.kind == "flat"  # terrain height 0 everywhere
        self._res: dart.collision.CollisionResult | None = None  # last DART step's contacts
        self._vl: list[float] | None = None  # velocities after the last DART step
        self._t = 0.0
        self.reset()

    # ------------------------------------------------------------------ properties
    @property
    def time(self) -> float:
        """Simulation time [s]."""
        return self._t

    @property
    def dart_step(self) -> float:
        """DART's time step [s]."""
        return self._dt

    @property
    def total_mass(self) -> float:
        """Mass of the DART skeleton [kg] (ExoParams.total_mass + the light links)."""
        return float(self._skel.getMass())

    @property
    def gravity(self) -> float:
        """Gravitational acceleration [m/s²]."""
        return GRAVITY

    # ------------------------------------------------------------------ reset
    def reset(self, q0: ArrayLike | None = None, *,
              position: Sequence[float] = (0.0, 0.0)) -> None:
        """Put the skeleton at rest in posture ``q0`` on the terrain, time 0.

        Parameters
        ----------
        q0 : (10,) array_like [rad], optional
            Joint angles (Table 1 order); ``params.q0`` by default.
        position : (2,) sequence [m]
            World x, y of the midpoint between the ankles.

        Raises
        ------
        ParameterError
            ``q0[i]`` not finite or outside the joint limits.
        """
        p = self.params
        q = np.array(p.q0 if q0 is None else q0, dtype=float)
        if q.shape != (N_JOINTS,):
            raise ParameterError("q0", q0, f"must have {N_JOINTS} entries")
        for i in range(N_JOINTS):
            if not (math.isfinite(q[i]) and p.q_min[i] <= q[i] <= p.q_max[i]):
                raise ParameterError(f"q0[{i + 1}]", float(q[i]),
                                     f"must be finite, in [{p.q_min[i]}, {p.q_max[i]}]")
        s = self._skel
        base_joint = s.getRootJoint()
        if self.base == "fixed":
            base_joint.setTransformFromParentBodyNode(dart.math.Isometry3())
        pos = np.zeros(s.getNumDofs())
        pos[self._idx] = q
        s.setPositions(pos)
        T_pel = self._placement(float(position[0]), float(position[1]))
        iso = dart.math.Isometry3()
        iso.set_matrix(T_pel)
        if self.base == "floating":
            pos[:6] = dart.dynamics.FreeJoint.convertToPositions(iso)
            s.setPositions(pos)
        else:
            base_joint.setTransformFromParentBodyNode(iso)
        self._pelvis_pose = None
        if self.base == "fixed":
            self._pelvis_pose = self._pelvis.getTransform().matrix().tolist()
        s.resetVelocities()
        s.resetAccelerations()
        s.resetCommands()
        self._cmd[:] = 0.0
        self._f_ext[:] = 0.0
        self._has_f_ext = False
        self._t = 0.0
        self._world.setTime(0.0)
        self._flags[:] = False
        self._limb_contact = False
        self._res = self._vl = None
        self._y_meas = None
        self._u[:] = 0.0
        if self._drive is not None:
            self._drive.reset()
        act = self.actuators
        if (any(act.encoder_bits) or act.imu_noise or act.imu_rate_noise
                or act.force_sensor_noise):
            self._sensors = Sensors(act, q)
        self._update_outputs(contacts="none")

    def _placement(self, x: float, y: float) -> NDArray[np.float64]:
        """Pelvis world pose (4, 4) for the current joint angles (see module docstring)."""
        z_ground = self.model.terrain.height_at(x)
        if self.base == "fixed":
            z_ground += FIXED_BASE_CLEARANCE
        return pelvis_placement(self._pelvis.getWorldTransform().matrix(),
                                self._feet[0].getWorldTransform().matrix(),
                                self._feet[1].getWorldTransform().matrix(),
                                self._sole_c, self._sole_h, x, y, z_ground)

    # ------------------------------------------------------------------ inputs
    def set_torques(self, tau: ArrayLike) -> None:
        """Set the joint torques held until changed [N·m], shape (10,), Table 1 order.

        Torques beyond ``params.tau_max`` are saturated by the actuator model (DART's force
        limits). Raises ``ValueError`` for a wrong shape or a non-finite torque.
        """
        t = np.asarray(tau, dtype=float)
        if t.shape != (N_JOINTS,):
            raise ValueError(f"tau must have shape ({N_JOINTS},), got {t.shape}")
        if not math.isfinite(sum(t.tolist())):  # a plain-float sum: cheaper than t.sum()
            bad = np.flatnonzero(~np.isfinite(t))
            if bad.size:  # (finite torques whose sum overflows are fine)
                j = int(bad[0]) + 1
                raise ValueError(f"tau[{j}] = {float(t[j - 1])!r} at t = {self._t:.6f} s "
                                 "is not finite")
        self._u[:] = t
        if self._cmd_slices:
            nb = self._n_base
            self._cmd[nb:nb + 5] = t[4::-1]  # DART order: joints 5..1, then 6..10
            self._cmd[nb + 5:nb + 10] = t[5:]
        else:
            self._cmd[self._idx] = t

    def set_external_force(self, f: ArrayLike) -> None:
        """Set a world-frame force on the pelvis origin, held until changed [N], shape (3,)."""
        v = np.asarray(f, dtype=float)
        if v.shape != (3,) or not np.isfinite(v).all():
            raise ValueError(f"F_ext must be 3 finite numbers [N], got {f!r}")
        self._f_ext[:] = v
        self._has_f_ext = bool(np.any(v != 0.0))

    # ------------------------------------------------------------------ stepping
    def advance(self, h: float) -> None:
        """Advance the simulation by exactly ``h`` [s] (any ``h >= 0``).

        Raises
        ------
        ValueError
            ``h`` negative or not finite.
        DivergenceError
            The state became non-finite or exploded (names time and joint).
        """
        if not (h >= 0.0 and math.isfinite(h)):
            raise ValueError(f"step size h = {h!r} s must be finite and >= 0")
        dt = self._dt
        if h == dt:  # the common case, what the general split below gives for it
            k, r = 1, 0.0
        else:
            k = int(math.floor(h / dt + 1e-9))
            r = h - k * dt
            if abs(r) <= 1e-9 * dt:
                r = 0.0
            elif r < 0.0:
                k -= 1
                r = h - k * dt
        t_end = self._t + h
        for _ in range(k):
            self._dart_step(dt)
        if r >= MIN_DART_STEP:
            self._world.setTimeStep(r)
            try:
                self._dart_step(r)
            finally:
                self._world.setTimeStep(dt)
        elif r > 0.0:
            self._skel.integratePositions(r)
        self._t = t_end
        self._world.setTime(t_end)
        self._update_outputs(contacts="step" if k > 0 or r >= MIN_DART_STEP else "keep")

    def _dart_step(self, dt: float) -> None:
        s = self._skel
        drive = self._drive
        if drive is None:
            s.setCommands(self._cmd)
        else:  # the joint torque the drive delivers from the held command
            v = self._vl if self._vl is not None else s.getVelocities().tolist()
            self._cmd_drive[self._idx] = drive.step(self._u, np.array(self._joint_order(v)), dt)
            s.setCommands(self._cmd_drive)
        if self._has_f_ext:
            self._pelvis.setExtForce(self._f_ext, self._zero3, False, True)
        self._world.step()
        vl = s.getVelocities().tolist()  # plain floats: cheaper than numpy for 16 values
        if not (math.isfinite(sum(vl)) and max(vl) < VELOCITY_LIMIT
                and min(vl) > -VELOCITY_LIMIT):
            self._diverged(s.getVelocities())
        self._vl = vl
        sensors = self._sensors
        if sensors is not None and sensors.encoders:
            order = self._joint_order
            sensors.sample(np.array(order(s.getPositions().tolist())),
                           np.array(order(vl)),
                           np.array(order(s.getAccelerations().tolist())), dt, self._dt)
        res = self._res = self._world.getLastCollisionResult()
        self._limb_contact = False
        for b in self._limbs:
            if res.inCollision(b):
                self._limb_contact = True
                self._flags[2] = True
                break

    def _diverged(self, v: NDArray[np.float64]) -> None:
        a = np.abs(v)
        bad = np.flatnonzero(~np.isfinite(a))
        d = int(bad[0]) if bad.size else int(np.argmax(a))
        joint = self._joint_of_dof.get(d)
        raise DivergenceError(self._world.getTime(), joint, float(v[d]),
                              f"velocity (limit {VELOCITY_LIMIT})")

    # ------------------------------------------------------------------ outputs
    def _update_outputs(self, *, contacts: str) -> None:
        """Fill the output vector; ``contacts``: ``"step"`` read the last DART step's
        contacts, ``"keep"`` keep the previous contact outputs (no DART step was made),
        ``"none"`` report unloaded feet (after reset)."""
        s = self._skel
        Tp = self._pelvis_pose if self._pelvis_pose is not None \
            else self._pelvis.getTransform().matrix().tolist()
        Tr = self._feet[0].getTransform().matrix().tolist()
        Tl = self._feet[1].getTransform().matrix().tolist()
        com = s.getCOM().tolist()
        y = self._y
        fz_r = fz_l = 0.0
        cop_r = cop_l = zmp = None
        if contacts == "keep":
            fz_r, fz_l = float(y[_I_FZR]), float(y[_I_FZL])
            cop_r, cop_l, zmp = (y[_S["cop_right"]].tolist(), y[_S["cop_left"]].tolist(),
                                 y[_S["zmp"]].tolist())
        elif contacts == "step":
            res = self._res if self._res is not None else self._world.getLastCollisionResult()
            cs = res.getContacts()
            if cs:
                touching = (res.inCollision(self._feet[0]), res.inCollision(self._feet[1]))
                fz_r, fz_l, cop_r, cop_l, zmp = foot_loads(
                    cs, self._sign(cs[0]), Tr, Tl, self._sole_c3, self._sole_h3, touching,
                    self._limb_contact)
        pp, pr, pl = pose_xyz_rpy(Tp), pose_xyz_rpy(Tr), pose_xyz_rpy(Tl)
        vel = self._vl if self._vl is not None else s.getVelocities().tolist()
        order = self._joint_order
        # FreeJoint velocities 3:6 are the pelvis origin's world velocity (dartpy 6.20; a
        # test checks this against BodyNode.getLinearVelocity)
        q, dq, ddq = (order(s.getPositions().tolist()), order(vel),
                      order(s.getAccelerations().tolist()))
        cop_r = pr[:2] if cop_r is None else cop_r
        cop_l = pl[:2] if cop_l is None else cop_l
        zmp = com[:2] if zmp is None else zmp
        omega = self._pelvis.getAngularVelocity().tolist() if self._n_base else [0.0] * 3
        tau = (np.clip(self._u, -self._tau_max, self._tau_max) if self._drive is None
               else self._drive.tau).tolist()
        true = [*q, *dq, *ddq, *pp[3:], *omega, *omega, fz_r, fz_l, *cop_r, *cop_l, *zmp,
                *tau]
        y[:] = [*q, *dq, *ddq, *pp, *(vel[3:6] if self._n_base else (0.0, 0.0, 0.0)),
                *com, fz_r, fz_l, *cop_r, *cop_l, *zmp, *pr[:3], *pl[:3], *pr[3:], *pl[3:],
                *true]
        if self._sensors is not None:
            self._measure(self._sensors, contacts != "keep", Tr, Tl, pr, pl, com)
        f = self._flags
        f[0] = fz_r > CONTACT_FORCE_MIN
        f[1] = fz_l > CONTACT_FORCE_MIN
        if not f[2]:
            z_ground = 0.0 if self._flat else self.model.terrain.height_at(pp[0])
            f[2] = self._limb_contact or pp[2] - z_ground < FALL_HEIGHT

    def _measure(self, sensors: Sensors, fresh: bool, Tr: list[list[float]],
                 Tl: list[list[float]], pr: list[float], pl: list[float],
                 com: list[float]) -> None:
        """Overwrite the measured outputs with the sensors' readings (``fresh``: new
        noise; after a step with no DART step the previous readings are kept)."""
        y = self._y
        if not fresh and self._y_meas is not None:
            y[_MEASURED] = self._y_meas
            return
        if sensors.encoders:
            y[_S["q"]], y[_S["dq"]], y[_S["ddq"]] = sensors.q, sensors.dq, sensors.ddq
        if sensors.noisy:
            att, rate, cells = sensors.noise()
            y[_S["pelvis_rpy"]] += att
            y[_S["pelvis_omega"]] += rate
            loads = []
            for k, (T, pose) in enumerate(((Tr, pr), (Tl, pl))):
                sc = self._sole_c
                c = [T[i][3] + T[i][0] * sc[0] + T[i][2] * sc[2] for i in (0, 1)]
                side = ("right", "left")[k]
                F, cop = sensors.foot(float(y[_S[f"F_z_{side}"]][0]),
                                      y[_S[f"cop_{side}"]].tolist(), pose[:2], pose[5], c,
                                      (self._sole_h[0], self._sole_h[1]),
                                      cells[4 * k:4 * k + 4])
                y[_S[f"F_z_{side}"]] = F
                y[_S[f"cop_{side}"]] = cop
                loads.append((F, cop))
            on = [(F, cop) for F, cop in loads if F > CONTACT_FORCE_MIN]
            total = sum(F for F, _ in on)
            y[_S["zmp"]] = ([sum(F * cop[i] for F, cop in on) / total for i in (0, 1)]
                            if on else com[:2])
        self._y_meas = y[_MEASURED]

    def _sign(self, contact: dart.collision.Contact) -> float:
        """+1 if ``contact.force`` acts on the exoskeleton, -1 if on the terrain (cached)."""
        if self._contact_sign == 0.0:
            frame = contact.collisionObject1.getShapeFrame()
            terrain = self.model.terrain_skeleton
            names = {terrain.getBodyNode(i).getName()
                     for i in range(terrain.getNumBodyNodes())}
            on_terrain = any(frame.getName().startswith(n + "_") for n in names)
            self._contact_sign = -1.0 if on_terrain else 1.0
        return self._contact_sign

    def output_vector(self) -> NDArray[np.float64]:
        """The flat real output vector (:data:`plant_fmu.outputs.REAL_OUTPUTS` order).

        Returned without copying: valid until the next ``advance``/``reset``; copy to keep.
        """
        return self._y

    def output_flags(self) -> NDArray[np.bool_]:
        """``[contact_right, contact_left, fallen]`` (not copied, like :meth:`output_vector`)."""
        return self._flags

    def outputs(self) -> PlantOutputs:
        """All outputs as a named, copied :class:`~plant_fmu.outputs.PlantOutputs`."""
        return PlantOutputs.from_vectors(self._y, self._flags)

    # ------------------------------------------------------------------ state
    def save_state(self) -> PlantState:
        """Snapshot of everything the continuation depends on (DART state, inputs, outputs)."""
        s = self._skel
        return PlantState(time=self._t, positions=s.getPositions().copy(),
                          velocities=s.getVelocities().copy(),
                          accelerations=s.getAccelerations().copy(),
                          commands=self._cmd.copy(), f_ext=self._f_ext.copy(),
                          outputs=self._y.copy(), flags=self._flags.copy(),
                          contact_sign=self._contact_sign, actuators=self._actuator_state())

    def _actuator_state(self) -> dict[str, object] | None:
        """The drive's and the sensors' state (JSON-safe), or None for the ideal plant."""
        if self._drive is None and self._sensors is None:
            return None
        d: dict[str, object] = {"u": self._u.tolist()}
        if self._drive is not None:
            d["drive"] = self._drive.state()
        if self._sensors is not None:
            d["sensors"] = self._sensors.state()
            d["y_meas"] = None if self._y_meas is None else self._y_meas.tolist()
        return d

    def _restore_actuators(self, d: dict[str, object] | None) -> None:
        if (d is None) != (self._drive is None and self._sensors is None):
            raise ValueError("the state's actuator model does not fit this plant's "
                             f"({'ideal' if d is None else 'with drive or sensors'})")
        if d is None:
            self._u[:] = self._cmd[self._idx]
            return
        self._u[:] = d["u"]  # type: ignore[index]
        if self._drive is not None:
            self._drive.restore(d["drive"])  # type: ignore[arg-type]
        if self._sensors is not None:
            self._sensors.restore(d["sensors"])  # type: ignore[arg-type]
            y = d.get("y_meas")
            self._y_meas = None if y is None else np.array(y, dtype=float)

    def restore_state(self, state: PlantState) -> None:
        """Continue from ``state`` (bit-identical to never having stopped).

        Raises ``ValueError`` if the state does not fit this plant's skeleton.
        """
        s = self._skel
        if state.positions.shape != (s.getNumDofs(),):
            raise ValueError(f"state has {state.positions.shape[0]} DOF, plant has "
                             f"{s.getNumDofs()} (base {self.base!r})")
        s.setPositions(state.positions)
        s.setVelocities(state.velocities)
        s.setAccelerations(state.accelerations)
        s.resetCommands()
        self._cmd[:] = state.commands
        self._f_ext[:] = state.f_ext
        self._has_f_ext = bool(np.any(self._f_ext != 0.0))
        self._y[:] = state.outputs
        self._flags[:] = state.flags
        self._contact_sign = state.contact_sign
        self._restore_actuators(state.actuators)
        self._res = self._vl = None
        self._t = state.time
        self._world.setTime(state.time)

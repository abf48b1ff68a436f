"""The stabiliser as an in-process master component (between reference and controller)."""

from __future__ import annotations

from controller.stabilizer.stabilizer import Stabilizer
from orchestrator.cosim.component import PythonComponent
from orchestrator.exo.scenario.blocks import joint_names

__all__ = ["MEASURED", "StabilizerBlock"]

MEASURED: tuple[str, ...] = tuple(
    [f"q[{i}]" for i in range(1, 11)] + [f"pelvis_rpy[{i}]" for i in (1, 2, 3)]
    + ["F_z_right", "F_z_left", "cop_right[1]", "cop_right[2]", "cop_left[1]", "cop_left[2]"]
    + [f"pelvis_omega[{i}]" for i in (1, 2, 3)])
"""Plant outputs the stabiliser reads (what a real exoskeleton measures)."""


class StabilizerBlock(PythonComponent):
    """:class:`controller.stabilizer.Stabilizer` as a block.

    Inputs: the plant outputs :data:`MEASURED` (same names). Outputs: ``q_ref[i]`` [rad],
    ``dq_ref[i]`` [rad/s], ``ddq_ref[i]`` [rad/s²] for the controller, and for recording
    ``com_est[1..3]`` [m] (estimated CoM), ``zmp_target[1..2]`` [m] and
    ``ankle_offset[1..4]``, ``hip_offset[1..4]`` [rad] (right pitch, right roll, left
    pitch, left roll), ``aim_right[1..2]``, ``aim_left[1..2]`` [m] (the footprint x, y each
    foot was last aimed at: :attr:`~controller.stabilizer.Stabilizer.aim`) and
    ``step_adjust[1..4]`` [m] (the capture-point adjustment: right x, right y, left x,
    left y).
    The reference sample is ``round(t / dt_ref)`` of the walking reference's grid.
    """

    def __init__(self, name: str, stabilizer: Stabilizer) -> None:
        super().__init__(name, inputs=list(MEASURED),
                         outputs=joint_names("q_ref", 10) + joint_names("dq_ref", 10)
                         + joint_names("ddq_ref", 10) + joint_names("com_est", 3)
                         + joint_names("zmp_target", 2) + joint_names("ankle_offset", 4)
                         + joint_names("hip_offset", 4) + joint_names("aim_right", 2)
                         + joint_names("aim_left", 2) + joint_names("step_adjust", 4))
        self.stabilizer = stabilizer
        t = stabilizer.ref.t
        self._t0 = float(t[0])
        self._dt_ref = float(t[1] - t[0])

    def initialize(self) -> None:
        self.stabilizer.reset()

    def step(self, t: float, h: float) -> None:
        x = self.inputs
        k = round((t - self._t0) / self._dt_ref)
        s = self.stabilizer
        q_ref, dq_ref, ddq_ref = s.step(k, x[0:10], x[10:13], (x[13], x[14]),
                                        (x[15:17], x[17:19]), x[19:22])
        o = self.outputs
        o[0:10], o[10:20], o[20:30] = q_ref, dq_ref, ddq_ref
        o[30:33] = s.com
        o[33:35] = s.zmp_target
        o[35:39] = s.offset.ravel()
        o[39:43] = s.hip_offset.ravel()
        o[43:47] = s.aim.ravel()
        o[47:51] = s.adjust.ravel()

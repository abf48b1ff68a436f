"""Rollback of the real ExoPlant.fmu through fmpy's FMI 2.0 API, in closed loop with the
TDE-iPIDESMC controller and a push (contacts making and breaking): save the FMU state (and a
copy of the controller) at t₁, run to t₂, restore, run to t₂ again → bit-identical outputs.
"""

from __future__ import annotations

import copy

import numpy as np
from fmpy import extract, read_model_description
from fmpy.fmi2 import FMU2Slave

from controller.factory import make_controller
from plant_fmu.outputs import N_REAL_OUTPUTS
from plant_fmu.params import ExoParams

H = 1e-3  # [s]
K1, K2 = 200, 600  # t₁ = 0.2 s, t₂ = 0.6 s
PUSH = (0.25, 0.35, 150.0)  # [s], [s], [N] lateral push on the pelvis


class _Loop:
    """The plant FMU (fmpy) + controller holding the default posture, stepped by index."""

    def __init__(self, fmu: FMU2Slave, md) -> None:
        self.fmu = fmu
        by = {v.name: v for v in md.modelVariables}
        self.vr_out = [v.valueReference for v in md.modelVariables
                       if v.causality == "output" and v.type == "Real"]
        self.vr_flags = [v.valueReference for v in md.modelVariables
                         if v.causality == "output" and v.type == "Boolean"]
        self.vr_tau = [by[f"tau[{i}]"].valueReference for i in range(1, 11)]
        self.vr_f = [by[f"F_ext[{i}]"].valueReference for i in range(1, 4)]
        names = [v.name for v in md.modelVariables
                 if v.causality == "output" and v.type == "Real"]
        self.iq = [names.index(f"q[{i}]") for i in range(1, 11)]
        self.idq = [names.index(f"dq[{i}]") for i in range(1, 11)]
        self.iddq = [names.index(f"ddq[{i}]") for i in range(1, 11)]
        self.ctrl = make_controller("tde-ipidesmc", dt=H)
        self.q_ref = np.array(ExoParams().q0)
        self.zero = np.zeros(10)

    def outputs(self) -> np.ndarray:
        y = np.array(self.fmu.getReal(self.vr_out))
        flags = np.array(self.fmu.getBoolean(self.vr_flags), dtype=float)
        return np.concatenate([y, flags])

    def run(self, k0: int, k1: int) -> np.ndarray:
        """Ticks k0..k1-1; returns the outputs after each step, shape (k1 - k0, n)."""
        rows = []
        for k in range(k0, k1):
            t = k * H
            y = np.array(self.fmu.getReal(self.vr_out))
            tau = self.ctrl.step(t, y[self.iq], y[self.idq], y[self.iddq], self.q_ref,
                                 self.zero, self.zero)
            self.fmu.setReal(self.vr_tau, tau.tolist())
            push = PUSH[2] if PUSH[0] <= t < PUSH[1] else 0.0
            self.fmu.setReal(self.vr_f, [0.0, push, 0.0])
            self.fmu.doStep(currentCommunicationPoint=t, communicationStepSize=H)
            rows.append(self.outputs())
        return np.array(rows)


def _open(path, tmp, name: str) -> tuple[FMU2Slave, object]:
    md = read_model_description(str(path))
    fmu = FMU2Slave(guid=md.guid, unzipDirectory=extract(str(path), str(tmp / name)),
                    modelIdentifier=md.coSimulation.modelIdentifier, instanceName=name)
    fmu.instantiate()
    fmu.setupExperiment(startTime=0.0)
    fmu.enterInitializationMode()
    fmu.exitInitializationMode()
    return fmu, md


def test_rollback_through_fmpy_is_bit_identical(plant_fmu_path, tmp_path):
    """fmi2GetFMUstate at t₁ = 0.2 s → run to t₂ = 0.6 s → fmi2SetFMUstate (twice, the same
    state) and rerun, and the serialised state in a fresh instance: all bit-identical."""
    fmu, md = _open(plant_fmu_path, tmp_path, "a")
    try:
        loop = _Loop(fmu, md)
        loop.run(0, K1)
        state = fmu.getFMUState()
        blob = fmu.serializeFMUState(state)
        ctrl_at_t1 = copy.deepcopy(loop.ctrl)
        first = loop.run(K1, K2)
        reruns = []
        for _ in range(2):
            fmu.setFMUState(state)
            loop.ctrl = copy.deepcopy(ctrl_at_t1)
            reruns.append(loop.run(K1, K2))
        fmu.freeFMUState(state)
        fmu.terminate()
    finally:
        fmu.freeInstance()
    other, md2 = _open(plant_fmu_path, tmp_path, "b")
    try:
        fresh = _Loop(other, md2)
        other.setFMUState(other.deserializeFMUState(blob))
        fresh.ctrl = copy.deepcopy(ctrl_at_t1)
        reruns.append(fresh.run(K1, K2))
        other.terminate()
    finally:
        other.freeInstance()
    for again in reruns:
        np.testing.assert_array_equal(again, first)
    # the window really is dynamic: the push moves the pelvis and a foot loses contact
    assert np.ptp(first[:, :-3], axis=0).max() > 1e-3
    assert np.ptp(first[:, -3:-1], axis=0).max() == 1.0  # contact_right / contact_left
    assert first.shape == (K2 - K1, N_REAL_OUTPUTS + 3)

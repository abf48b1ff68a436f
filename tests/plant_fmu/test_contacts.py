"""The plant's contact outputs (per-foot F_z and CoP, ZMP, contact flags) against a
per-contact reference written here with numpy from DART's contact list, on a run that
stands on both feet, shifts onto one foot and falls onto a limb."""

import numpy as np
import pytest

from plant_fmu.outputs import REAL_SLICES as S
from plant_fmu.plant import CONTACT_FORCE_MIN, ExoPlant

from .helpers import KD, KP

SOLE_TOL = 0.01  # [m] margin of the sole footprint, as documented for a fall


def _reference(plant: ExoPlant, sign: float) -> tuple[float, float, object, object, object]:
    """Per-contact sums by the documented assignment rules (numpy, independent code)."""
    res = plant.model.world.getLastCollisionResult()
    cs = res.getContacts()
    if not cs:
        return 0.0, 0.0, None, None, None
    p = np.array([c.point for c in cs])[:, :2]  # [m]
    f = sign * np.array([c.force for c in cs])[:, 2]  # [N] vertical force on the body
    feet = [plant.model.bodies[n] for n in ("right_foot", "left_foot")]
    touch = [res.inCollision(b) for b in feet]
    limbs = any(res.inCollision(plant.model.bodies[n]) for n in
                ("pelvis", "right_thigh", "right_shank", "left_thigh", "left_shank"))
    T = [b.getTransform().matrix() for b in feet]
    par = plant.params
    centre = np.array([(par.l_ff - par.l_fb) / 2, 0.0, -par.l_fh / 2, 1.0])
    half = np.array([par.foot_length / 2, par.foot_width / 2])
    if not limbs and touch[0] != touch[1]:
        on = [np.full(len(cs), touch[0]), np.full(len(cs), touch[1])]
    elif limbs:
        local = [(p - Tf[:2, 3]) @ Tf[:2, :2] - centre[:2] for Tf in T]  # foot x, y axes
        on_r = np.all(np.abs(local[0]) <= half + SOLE_TOL, axis=1)
        on = [on_r, ~on_r & np.all(np.abs(local[1]) <= half + SOLE_TOL, axis=1)]
    else:
        d = [np.sum((p - (Tf @ centre)[:2]) ** 2, axis=1) for Tf in T]
        on = [d[0] <= d[1], d[0] > d[1]]

    def cop(mask: np.ndarray) -> object:
        return None if f[mask].sum() <= 0 else (p[mask] * f[mask, None]).sum(0) / f[mask].sum()

    if not limbs and touch[0] != touch[1] and f.sum() <= 0:
        return 0.0, 0.0, None, None, None
    return f[on[0]].sum(), f[on[1]].sum(), cop(on[0]), cop(on[1]), cop(np.ones_like(on[0]))


@pytest.fixture(scope="module")
def contact_run() -> list[tuple[str, tuple, np.ndarray, np.ndarray]]:
    """(case, reference, outputs, flags) after every step of: 0.3 s standing under a PD,
    0.4 s with a hip torque offset shifting the weight, then 1.8 s of zero torques (it falls onto a limb)."""
    plant = ExoPlant()
    q0 = np.array(plant.params.q0)
    for _ in range(100):  # settle, then fix the sign of contact.force on the body
        y = plant.output_vector()
        plant.set_torques(KP * (q0 - y[:10]) - KD * y[10:20])
        plant.advance(1e-3)
    cs = plant.model.world.getLastCollisionResult().getContacts()
    sign = 1.0 if sum(c.force[2] for c in cs) > 0 else -1.0  # the ground pushes up
    out = []
    for k in range(2500):
        y = plant.output_vector()
        tau = KP * (q0 - y[:10]) - KD * y[10:20] if k < 700 else np.zeros(10)
        if 200 <= k < 700:
            tau[3] += 40.0
            tau[6] -= 60.0
        plant.set_torques(tau)
        plant.advance(1e-3)
        res = plant.model.world.getLastCollisionResult()
        feet = [res.inCollision(plant.model.bodies[n]) for n in ("right_foot", "left_foot")]
        limbs = plant.output_flags()[2] and any(
            res.inCollision(plant.model.bodies[n]) for n in
            ("pelvis", "right_thigh", "right_shank", "left_thigh", "left_shank"))
        case = "limb" if limbs else "both" if all(feet) else "single" if any(feet) else "air"
        out.append((case, _reference(plant, sign), plant.output_vector().copy(),
                    plant.output_flags().copy()))
    return out


def test_run_covers_both_feet_single_support_and_a_fall(contact_run):
    """The run has steps on both feet, on one foot and with a limb on the ground."""
    cases = [c for c, *_ in contact_run]
    assert min(cases.count(c) for c in ("both", "single", "limb")) >= 20, \
        {c: cases.count(c) for c in set(cases)}


def test_foot_loads_equal_the_per_contact_reference(contact_run):
    """F_z, CoPs and ZMP equal the per-contact sums (1e-9 of 1 kN, 1e-9 m), with the fallbacks."""
    w = 1e3  # [N] force scale (the weight is 0.85 kN)
    for case, (fr, fl, cr, cl, z), y, flags in contact_run:
        assert abs(y[S["F_z_right"]][0] - fr) <= 1e-9 * w, case
        assert abs(y[S["F_z_left"]][0] - fl) <= 1e-9 * w, case
        ankle_r, ankle_l, com = y[S["ankle_right"]][:2], y[S["ankle_left"]][:2], y[S["com"]][:2]
        for got, ref, fallback in ((y[S["cop_right"]], cr, ankle_r),
                                   (y[S["cop_left"]], cl, ankle_l), (y[S["zmp"]], z, com)):
            np.testing.assert_allclose(got, fallback if ref is None else ref, rtol=0,
                                       atol=1e-9, err_msg=case)
        assert flags[0] == (fr > CONTACT_FORCE_MIN) and flags[1] == (fl > CONTACT_FORCE_MIN)

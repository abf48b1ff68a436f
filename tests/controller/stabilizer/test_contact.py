"""Support handover on measured contact: the hysteresis rule on synthetic load sequences,
its configuration, and the stabiliser holding an early touchdown where it landed."""

from __future__ import annotations

import numpy as np
import pytest

from confcheck import ConfigError
from controller.gait.planner import plan_gait
from controller.stabilizer.config import StabilizerConfig
from controller.stabilizer.contact import in_contact
from controller.stabilizer.reference import walking_reference
from controller.stabilizer.stabilizer import Stabilizer
from plant_fmu.params import ExoParams


def _run(was: bool, loads: list[float], on: float, off: float) -> list[bool]:
    out = []
    for F in loads:
        was = bool(in_contact(was, F, on, off))
        out.append(was)
    return out


def test_hysteresis_enters_above_on_and_leaves_below_off():
    """With F_on = 100 N and F_off = 50 N, from out of contact: 99 N and exactly 100 N do
    not enter, 101 N does; once in, 80 N, 55 N and exactly 50 N keep contact, 49.9 N leaves;
    then 70 N (inside the band) stays out and 100.5 N enters again."""
    loads = [0.0, 60.0, 99.0, 100.0, 101.0, 80.0, 55.0, 50.0, 49.9, 70.0, 100.5]
    want = [False, False, False, False, True, True, True, True, False, False, True]
    assert _run(False, loads, 100.0, 50.0) == want


def test_hysteresis_band_keeps_either_state():
    """A load that stays inside the band (60-90 N for F_on = 100 N, F_off = 50 N) keeps
    whatever state the foot had: contact from a loaded start, none from an unloaded one; a
    flicker through the band at touchdown (30, 120, 70, 40 N) gives one entry and one
    exit only with the dip below 50 N."""
    band = [60.0, 90.0, 75.0, 60.0]
    assert _run(True, band, 100.0, 50.0) == [True] * 4
    assert _run(False, band, 100.0, 50.0) == [False] * 4
    assert _run(False, [30.0, 120.0, 70.0, 60.0, 40.0], 100.0, 50.0) == \
        [False, True, True, True, False]


@pytest.mark.parametrize(("values", "key"), [
    ({"contact_on": 50.0, "contact_off": 50.0}, "stabilizer.contact_off"),
    ({"contact_on": 15.0}, "stabilizer.contact_off"),  # below the default contact_off
    ({"contact_off": -1.0}, "stabilizer.contact_off"),
    ({"contact_on": -5.0, "contact_off": -10.0}, "stabilizer.contact_on"),
    ({"contact_handover": "yes"}, "stabilizer.contact_handover"),
])
def test_bad_contact_keys_name_the_key(values, key):
    """A contact_off at or above contact_on (the given one, or the default 20 N), negative
    thresholds and a non-boolean switch raise ConfigError naming the key."""
    with pytest.raises(ConfigError, match=key.replace(".", r"\.")):
        StabilizerConfig(**values)


@pytest.fixture(scope="module")
def walk():
    params = ExoParams()
    return params, walking_reference(plan_gait(None, params), params, StabilizerConfig())


def _early_touchdown(params, ref, cfg, early: float):
    """Step a stabiliser on the reference's own joint angles through the left swing that
    ends at the planned touchdown after 4.82 s, loading the left foot ``early`` [s] before
    that touchdown (850 N shared equally from then on); returns the stabiliser's left
    aimed ankle (planned ankle plus footprint shift, x, y) [m] and its left swing
    correction z [m] per sample from the contact to the touchdown, and those samples."""
    st = Stabilizer(ref, params, cfg, 1e-3)
    plan = ref.plan
    k_mid = int(np.searchsorted(ref.t, 4.82))
    assert not plan.stance_flags[k_mid, 1] and plan.stance_flags[k_mid, 0]
    k_td = k_mid + int(np.argmax(plan.stance_flags[k_mid:, 1]))  # planned touchdown
    k_on = k_td - round(early / 1e-3)
    aimed, z = [], []
    for k in range(int(np.searchsorted(ref.t, 4.35)), k_td + 1):
        flags = plan.stance_flags[k].copy()
        if k >= k_on:
            flags[1] = True
        F = 850.0 * flags / max(int(flags.sum()), 1)
        cop = (plan.ankle_right[k, :2], plan.ankle_left[k, :2])
        st.step(k, ref.q[k], np.zeros(3), (float(F[0]), float(F[1])), cop)
        if k >= k_on:
            aimed.append(plan.ankle_left[k, :2] + st.foot_shift[1])
            z.append(st.swing_corr[1, 2])
    return np.array(aimed), np.array(z), (k_on, k_td)


def test_an_early_touchdown_is_held_where_it_landed(walk):
    """Loaded 0.08 s before its planned touchdown (double-support settling off), the left
    foot's aimed ankle stays where it was at the contact sample (within 1e-12 m) up to the planned touchdown with contact
    handover on, while the plan moves it on over that time (by more than 1 mm: without
    the handover the aim follows the plan); the swing correction's height falls by the
    planned descent over those samples, less its T_reanchor fade."""
    params, ref = walk
    # T_settle = 0: the "measured" foot here is the reference's own q, which moves on with
    # the plan, and double-support settling would follow it (a real foot stays put)
    aimed, z, (k_on, k_td) = _early_touchdown(
        params, ref, StabilizerConfig(contact_handover=True, T_settle=0.0), 0.08)
    plan_move = np.abs(ref.plan.ankle_left[k_td, :2] - ref.plan.ankle_left[k_on, :2]).max()
    assert plan_move > 1e-3
    np.testing.assert_allclose(aimed[1:], np.repeat(aimed[1:2], len(aimed) - 1, axis=0),
                               rtol=0, atol=1e-12)
    descent = ref.plan.ankle_left[k_td, 2] - ref.plan.ankle_left[k_on, 2]  # < 0 [m]
    assert descent < -1e-4
    assert -descent * 0.5 < z[-1] - z[0] < -descent + 1e-12
    off, _, _ = _early_touchdown(params, ref, StabilizerConfig(T_settle=0.0), 0.08)
    assert np.abs(off[-1] - off[0]).max() > 1e-3

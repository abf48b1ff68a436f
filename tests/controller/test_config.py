"""Configuration validation and the make_controller factory."""

from __future__ import annotations

from importlib import resources

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

import controller
from confcheck import ConfigError
from controller import (
    KINDS,
    PIDConfig,
    TDEiPIDESMCConfig,
    make_config,
    make_controller,
    min_joint_inertia,
)
from controller.nominal import tde_coupling_number
from controller.tuning import load_tuning
from plant_fmu.params import ExoParams

TWO = {"dt": 1e-3, "Kp": (1.0, 2.0), "Ki": (0.0, 0.0), "Kd": (1.0, 1.0), "tau_max": (10.0, np.inf)}
ESMC2 = {**TWO, "alpha": (1.0, 1.0), "c": (5.0, 5.0), "E": (1.0, 1.0), "eta": (1.0, 1.0),
         "delta": (0.1, 0.1)}


@pytest.mark.parametrize("key, value, named", [
    ("Kp", (1.0, -2.0), "controller.Kp[2]"),
    ("Kd", (1.0,), "controller.Kd"),
    ("Ki", (1.0, float("nan")), "controller.Ki[2]"),
    ("tau_max", (0.0, 1.0), "controller.tau_max[1]"),
    ("alpha", (1.0, 0.0), "controller.alpha[2]"),
    ("c", (1.0, -1.0), "controller.c[2]"),
    ("eta", (0.0, 1.0), "controller.eta[1]"),
    ("delta", (1.0, "x"), "controller.delta[2]"),
    ("eps_steps", 0, "controller.eps_steps"),
    ("eps_steps", 1.5, "controller.eps_steps"),
    ("estimate_ddy", 1, "controller.estimate_ddy"),
    ("tde_window", -1e-3, "controller.tde_window"),
    ("tde_window", 0.5, "controller.tde_window"),
    ("tde_window", float("nan"), "controller.tde_window"),
    ("dt", -1e-3, "controller.dt"),
])
def test_bad_config_value_raises_config_error_naming_key(key, value, named):
    """A bad value raises ConfigError whose key names the parameter and 1-based joint."""
    with pytest.raises(ConfigError) as info:
        TDEiPIDESMCConfig(**{**ESMC2, key: value})
    assert info.value.key == named
    assert isinstance(info.value, ValueError)


def test_config_is_frozen_and_keyword_only():
    """Configs are immutable and refuse positional arguments."""
    cfg = PIDConfig(**TWO)
    with pytest.raises(AttributeError):
        cfg.dt = 2.0  # type: ignore[misc]
    with pytest.raises(TypeError):
        PIDConfig(1e-3, (1.0,), (0.0,), (0.0,), (1.0,))  # type: ignore[misc]


def test_unknown_kind_names_controller_type():
    """An unknown controller kind raises ConfigError naming controller.type."""
    with pytest.raises(ConfigError) as info:
        make_controller("lqr", dt=1e-3)
    assert info.value.key == "controller.type"


def test_unknown_override_and_wrong_length_are_named():
    """Typos and per-joint lists of the wrong length name their key."""
    with pytest.raises(ConfigError) as info:
        make_controller("pid", dt=1e-3, overrides={"Kpp": 1.0})
    assert info.value.key == "controller.Kpp"
    with pytest.raises(ConfigError) as info:
        make_controller("tde-ipid", dt=1e-3, overrides={"alpha": [1.0, 2.0]})
    assert info.value.key == "controller.alpha"
    with pytest.raises(ConfigError) as info:
        make_controller("tde-ipid", dt=1e-3, overrides={"Kp": [1.0] * 9 + [-1.0]})
    assert info.value.key == "controller.Kp[10]"


def test_common_tuning_is_one_procedure_for_all_three_laws():
    """tuning = "common": PID gains = M̄·iPID gains with M̄ = 1/α; iPID poles -λ, -r_s λ,
    -r_i λ; c = r_s λ and K/Δ = rλ (ESMC layer poles), from the [exoskeleton] data."""
    tun = load_tuning()["exoskeleton"]
    lam, ratio = tun["bandwidth"], tun["s_pole_ratio"]
    mu, lam_i = tun["slow_pole_ratio"] * lam, tun["integral_pole_ratio"] * lam
    pid, ipid, esmc = (make_config(k, dt=1e-3, tuning="common") for k in KINDS)
    m_bar = np.asarray(tun["Mbar"])
    np.testing.assert_allclose(1.0 / np.asarray(ipid.alpha), m_bar)
    for key in ("Kp", "Ki", "Kd"):
        np.testing.assert_allclose(getattr(pid, key), m_bar * np.asarray(getattr(ipid, key)))
        np.testing.assert_allclose(getattr(esmc, key), getattr(ipid, key))
    roots = np.sort(np.roots([1.0, ipid.Kd[0], ipid.Kp[0], ipid.Ki[0]]).real)
    np.testing.assert_allclose(roots, [-lam, -mu, -lam_i], rtol=1e-9)
    np.testing.assert_allclose(esmc.c, mu)
    np.testing.assert_allclose(np.asarray(esmc.K) / np.asarray(esmc.delta), ratio * lam)
    np.testing.assert_allclose(ipid.alpha, esmc.alpha)
    np.testing.assert_allclose(pid.tau_max, ExoParams().tau_max)


def test_default_alpha_satisfies_tde_stability_condition():
    """Default α exceeds 1/(2 min M_ii) of the nominal model on every joint, and the
    coupled number κ of the nominal swing legs is < 2 (here ≤ 1)."""
    cfg = make_config("tde-ipid", dt=1e-3)
    assert np.all(np.asarray(cfg.alpha) > 1.0 / (2.0 * min_joint_inertia(ExoParams())))
    assert tde_coupling_number(ExoParams(), cfg.alpha) <= 1.0


def test_mbar_follows_the_nominal_model():
    """For a nominal model other than the default (no actuator armature: ankle inertia ~4x
    smaller; a 50 kg / 1.55 m wearer) the default Mbar is rescaled so that its coupled TDE
    number on that model equals the default's on the default model, and the per-joint
    condition alpha > 1/(2 min M_ii) still holds."""
    k0 = tde_coupling_number(ExoParams(), make_config("tde-ipid", dt=1e-3).alpha)
    for p in (ExoParams(armature=(0.0,) * 10), ExoParams(body_mass=50.0, body_height=1.55)):
        cfg = make_config("tde-ipid", dt=1e-3, params=p)
        assert tde_coupling_number(p, cfg.alpha) == pytest.approx(k0, rel=1e-9)
        assert np.all(np.asarray(cfg.alpha) > 1.0 / (2.0 * min_joint_inertia(p)))


def test_gains_follow_the_sample_period():
    """At dt = 2 and 4 ms Mbar grows with dt up to coupled kappa 1.9 (kappa of the default is
    1): x1.9 at both; the poles shrink by what Mbar could not follow (1.9/2, 1.9/4), so
    Kp/Kd * dt / Mbar (the stance-leg Routh ratio) never exceeds the 1 ms value; at 0.5 ms
    everything is as tuned."""
    base = make_config("tde-ipidesmc", dt=1e-3)
    assert make_config("tde-ipidesmc", dt=5e-4).alpha == base.alpha
    r0 = base.Kp[0] / base.Kd[0] * 1e-3 * base.alpha[0]
    for dt, pole in ((2e-3, 0.95), (4e-3, 0.475)):
        cfg = make_config("tde-ipidesmc", dt=dt)
        np.testing.assert_allclose(np.asarray(base.alpha) / np.asarray(cfg.alpha), 1.9)
        np.testing.assert_allclose(cfg.Kd[0], 212.0 * pole)
        assert cfg.Kp[0] / cfg.Kd[0] * dt * cfg.alpha[0] <= r0 * (1 + 1e-12)


def test_model_not_joint_count_picks_the_tuning():
    """model= picks the tuning section: a generic plant with 10 joints gets [generic]
    (alpha, unlimited torque), the exoskeleton [exoskeleton] (Mbar, ExoParams.tau_max);
    no model means the exoskeleton without n_joints and generic with it."""
    generic = load_tuning()["generic"]
    cfg = make_config("tde-ipid", dt=1e-3, n_joints=10, model="generic")
    assert cfg.alpha == (generic["alpha"],) * 10 and cfg.tau_max == (np.inf,) * 10
    exo = make_config("tde-ipid", dt=1e-3, n_joints=10, model="exoskeleton")
    assert exo == make_config("tde-ipid", dt=1e-3) and exo.tau_max == ExoParams().tau_max
    assert make_config("tde-ipid", dt=1e-3, n_joints=10) == cfg
    for kwargs, key in (({"model": "exoskeleton", "n_joints": 2}, "controller.n_joints"),
                        ({"model": "generic"}, "controller.n_joints"),
                        ({"model": "robot"}, "controller.model"),
                        ({"model": "generic", "n_joints": 10, "params": ExoParams()},
                         "controller.model")):
        with pytest.raises(ConfigError) as info:
            make_config("pid", dt=1e-3, **kwargs)
        assert info.value.key == key


def test_overrides_scalar_broadcast_and_pid_torque_units():
    """A scalar override applies to all joints; PID Kp overrides are taken as torque gains."""
    cfg = make_config("pid", dt=1e-3, overrides={"Kp": 1e4, "type": "pid"})
    assert cfg.Kp == (1e4,) * 10
    cfg = make_config("tde-ipidesmc", dt=1e-3, n_joints=2, overrides={"bandwidth": [10, 40]})
    np.testing.assert_allclose(cfg.c, [10, 40])
    np.testing.assert_allclose(cfg.Kp, [300, 4800])


def test_tuning_file_ships_as_package_data():
    """controller/tuning.toml is reachable through importlib.resources (package data)."""
    assert resources.files(controller).joinpath("tuning.toml").is_file()


_values = st.one_of(st.floats(allow_nan=True, allow_infinity=True), st.integers(-5, 5),
                    st.text(max_size=3), st.booleans(), st.none(),
                    st.lists(st.floats(allow_nan=True), max_size=11))


@settings(max_examples=150, deadline=None)
@given(kind=st.sampled_from(KINDS), key=st.sampled_from(controller.OVERRIDE_KEYS),
       value=_values)
def test_fuzzed_overrides_give_a_controller_or_a_config_error(kind, key, value):
    """Any override value either builds a controller or raises ConfigError (never another error)."""
    try:
        ctrl = make_controller(kind, dt=1e-3, n_joints=2, overrides={key: value})
    except ConfigError as exc:
        assert exc.key.startswith("controller.")
    else:
        assert ctrl.n_joints == 2

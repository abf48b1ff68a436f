"""Property-based fuzzing of the config loaders (issue 8): load, or raise ConfigError.

Random values of every type TOML can carry (and Python-only ones for the mapping entry
points), random nested tables and arrays, near-valid numbers around the defaults, unknown
keys and raw text: a loader must return a valid config or raise
:class:`confcheck.ConfigError` naming a key, never another exception, and must not
hang (hypothesis ``deadline``).
"""

from __future__ import annotations

import contextlib
import dataclasses
import datetime
import math
import signal
import tempfile
import time
import tomllib
from collections.abc import Iterator, Mapping
from pathlib import Path
from typing import Any

from hypothesis import HealthCheck, example, given, settings
from hypothesis import strategies as st

from confcheck import ConfigError
from controller import KINDS, OVERRIDE_KEYS, make_config
from controller.config import TDEiPIDConfig, TDEiPIDESMCConfig
from controller.gait.config import TERRAINS, GaitConfig, load_gait_config
from controller.stabilizer.config import StabilizerConfig
from controller.tuning import MODELS
from orchestrator.cosim.master import ALGORITHMS
from orchestrator.cosim.sweep.distributions import draw_column
from orchestrator.exo.scenario import load_scenario, scenario_from_mapping
from orchestrator.exo.scenario.config import SECTIONS
from orchestrator.exo.scenario.plant_section import BASES
from orchestrator.exo.sweep import sweep_spec_from_mapping

FUZZ = settings(max_examples=200, deadline=5000, derandomize=True,
                suppress_health_check=[HealthCheck.too_slow, HealthCheck.filter_too_much])

CALL_LIMIT = 20.0  # [s] a loader call taking longer than this counts as a hang


@contextlib.contextmanager
def bounded(seconds: float = CALL_LIMIT) -> Iterator[None]:
    """Fail (AssertionError) if the block runs longer than ``seconds`` [s] (SIGALRM)."""
    def hang(signum: int, frame: object) -> None:
        raise AssertionError(f"loader call still running after {seconds} s (hang)")

    previous = signal.signal(signal.SIGALRM, hang)
    outer, _ = signal.setitimer(signal.ITIMER_REAL, seconds)  # pytest-timeout's, if any
    started = time.monotonic()
    try:
        yield
    finally:
        signal.setitimer(signal.ITIMER_REAL, 0.0)
        signal.signal(signal.SIGALRM, previous)
        if outer > 0.0:  # give the per-test timeout back what is left of it
            signal.setitimer(signal.ITIMER_REAL,
                             max(outer - (time.monotonic() - started), 1e-3))


def test_bounded_fires_on_a_hang() -> None:
    """The hang guard used below really interrupts a call that runs too long."""
    import time
    start = time.monotonic()
    try:
        with bounded(0.2):
            time.sleep(5.0)
    except AssertionError as err:
        assert "hang" in str(err) and time.monotonic() - start < 2.0
    else:
        raise AssertionError("bounded() did not fire")


def mostly(common: st.SearchStrategy[Any], rare: st.SearchStrategy[Any],
           one_in: int = 5) -> st.SearchStrategy[Any]:
    """``rare`` about once in ``one_in`` draws, else ``common`` (explicit weighting)."""
    return st.integers(0, one_in - 1).flatmap(lambda k: rare if k == 0 else common)


HUGE = st.sampled_from([10**400, -(10**400), 2**1024, 2**63, -(2**63) - 1])
SCALARS = st.one_of(
    st.booleans(), st.integers(), HUGE, st.floats(), st.floats(-2.0, 2.0),
    st.text(max_size=12), st.sampled_from(TERRAINS + ("FLAT", "", "stairs ")),
    st.datetimes(), st.dates(), st.times(),
)
WILD = st.recursive(
    SCALARS, lambda inner: st.one_of(st.lists(inner, max_size=4),
                                     st.dictionaries(st.text(max_size=6), inner, max_size=4)),
    max_leaves=8)

GAIT_FIELDS = {f.name: f for f in dataclasses.fields(GaitConfig)}
GAIT_DEFAULTS = {name: f.default for name, f in GAIT_FIELDS.items()}


def near(default: Any) -> st.SearchStrategy[Any]:
    """Values of the default's type around it (0, negatives, ×0.1 … ×10, boundaries, huge)."""
    if default is None:
        return st.floats(-1.0, 2.0)
    if isinstance(default, int):
        return st.one_of(st.integers(-3, 3 * default + 3), HUGE)
    if isinstance(default, float):
        return st.one_of(st.floats(-2.0 * abs(default) - 0.1, 10.0 * abs(default) + 0.1),
                         st.sampled_from([0.0, -0.0, default, 2 * default, default / 4,
                                          math.inf, math.nan, math.ulp(0.0)]), HUGE)
    return st.sampled_from(TERRAINS)


def gait_mappings(python_only: bool) -> st.SearchStrategy[dict[str, Any]]:
    """Partial gait tables: each known key near-valid or wild, plus unknown keys."""
    extra = [st.none()] if python_only else []  # TOML has no null
    values = {name: st.one_of(near(default), WILD, *extra)
              for name, default in GAIT_DEFAULTS.items()}
    known = st.fixed_dictionaries({}, optional=values)
    unknown = st.dictionaries(st.text(max_size=10), WILD, max_size=2)
    return st.tuples(known, st.one_of(st.just({}), unknown)).map(lambda kv: {**kv[1], **kv[0]})


def check_gait(cfg: GaitConfig) -> None:
    """A loaded GaitConfig satisfies the constraints its docstring states."""
    assert cfg.terrain in TERRAINS
    for name in ("steps", "stair_count"):
        value = getattr(cfg, name)
        assert isinstance(value, int) and not isinstance(value, bool) and value >= 0
    for name in GAIT_FIELDS:
        value = getattr(cfg, name)
        if name in ("steps", "stair_count", "terrain") or value is None:
            continue
        if name == "scale_to_body":
            assert isinstance(value, bool)
            continue
        assert type(value) is float and math.isfinite(value), name
    assert 0.0 < cfg.T_d < cfg.T_c and 0.0 < cfg.dt <= cfg.T_d / 4.0
    assert cfg.T_o is None or cfg.T_d < cfg.T_o < cfg.T_c
    assert cfg.L is None or 0.0 < cfg.L < 2.0 * cfg.D_s


def check_key(err: ConfigError, where: str, mapping: Mapping[str, Any]) -> None:
    """The ConfigError names a key under ``where`` that exists or was given."""
    assert err.key.startswith(where + "."), err.key
    leaf = err.key[len(where) + 1:]
    assert leaf in GAIT_FIELDS or leaf in mapping, err.key
    assert "\n" not in str(err).strip()


@FUZZ
@given(mapping=gait_mappings(python_only=True), where=st.sampled_from(["gait", "walk.gait"]))
def test_gait_from_mapping(mapping: dict[str, Any], where: str) -> None:
    """GaitConfig.from_mapping on random tables: a valid config or a ConfigError naming a key."""
    try:
        with bounded():
            cfg = GaitConfig.from_mapping(mapping, where=where)
    except ConfigError as err:
        check_key(err, where, mapping)
    else:
        check_gait(cfg)


@FUZZ
@given(value=st.one_of(WILD, st.none(), st.binary(max_size=8), st.just(object())))
def test_gait_from_non_mapping(value: Any) -> None:
    """A gait table that is not a mapping at all is a ConfigError on the table's key."""
    if isinstance(value, Mapping):
        value = [value]
    try:
        with bounded():
            GaitConfig.from_mapping(value)
    except ConfigError as err:
        assert err.key == "gait"
    else:
        raise AssertionError(f"accepted {value!r}")


def toml_value(value: Any) -> str:
    """TOML text of a value (ints, floats incl. inf/nan, strings, dates, arrays, tables)."""
    if isinstance(value, bool):
        return "true" if value else "false"
    if isinstance(value, int):
        return str(value)
    if isinstance(value, float):
        return "nan" if math.isnan(value) else "inf" if value == math.inf else \
            "-inf" if value == -math.inf else repr(value)
    if isinstance(value, str):
        return '"' + "".join(f"\\u{ord(c):04x}" if c in '"\\' or ord(c) < 0x20 or ord(c) == 0x7f
                             else c for c in value) + '"'
    if isinstance(value, (datetime.datetime, datetime.date, datetime.time)):
        return value.isoformat()
    if isinstance(value, list):
        return "[" + ", ".join(toml_value(v) for v in value) + "]"
    if isinstance(value, dict):
        return "{" + ", ".join(f"{toml_value(str(k))} = {toml_value(v)}"
                               for k, v in value.items()) + "}"
    raise TypeError(type(value))


@FUZZ
@given(mapping=gait_mappings(python_only=False), table=st.booleans())
def test_gait_toml_file(mapping: dict[str, Any], table: bool) -> None:
    """load_gait_config on random TOML files: a valid config or a ConfigError naming the file."""
    text = "".join(f"{toml_value(k)} = {toml_value(v)}\n" for k, v in mapping.items())
    text = ("[gait]\n" + text) if table else text
    tomllib.loads(text)  # the fuzz input is real TOML, so values (not syntax) are tested
    with tempfile.TemporaryDirectory() as work:
        path = Path(work) / "gait.toml"
        path.write_text(text, encoding="utf-8")
        try:
            with bounded():
                cfg = load_gait_config(path)
        except ConfigError as err:
            assert str(path) in str(err) and "\n" not in str(err).strip()
            assert err.key.startswith("gait")
        else:
            check_gait(cfg)


@FUZZ
@example(text="T_c = " + "[" * 1000 + "]" * 1000)
@given(text=st.one_of(st.text(max_size=200),
                      st.lists(st.sampled_from(["[gait]", "[[gait]]", "T_c = ", "= 1", "T_d",
                                                "0.8", "[", "]", "{", "}", '"', "'''", "\n",
                                                "steps = 1e3", "terrain = stairs", "#", "."]),
                               max_size=30).map("".join)))
def test_gait_toml_garbage(text: str) -> None:
    """Arbitrary text as a gait TOML file: a config or a ConfigError, never another error."""
    with tempfile.TemporaryDirectory() as work:
        path = Path(work) / "gait.toml"
        path.write_text(text, encoding="utf-8")
        try:
            with bounded():
                cfg = load_gait_config(path)
            check_gait(cfg)
        except ConfigError as err:
            assert str(path) in str(err) or err.key.startswith("gait")


CTRL_NEAR = {"bandwidth": 100.0, "alpha_margin": 2.0, "s_pole_ratio": 2.0, "Kp": 3e4,
             "Ki": 1e6, "Kd": 300.0, "alpha": 0.05, "c": 100.0, "E": 100.0, "eta": 10.0,
             "delta": 1.0, "tau_max": 100.0}


def ctrl_value(key: str) -> st.SearchStrategy[Any]:
    """A controller override: near-valid scalar, per-joint list (right or wrong length), wild."""
    if key == "eps_steps":
        return st.one_of(st.integers(-2, 5), HUGE, WILD)
    if key == "estimate_ddy":
        return st.one_of(st.booleans(), WILD)
    if key == "tde_window":
        return st.one_of(st.floats(-1e-3, 0.2), st.sampled_from([math.inf, math.nan, 1e300]),
                         WILD)
    if key == "type":
        return st.one_of(st.sampled_from(KINDS), WILD)
    scalar = st.one_of(near(CTRL_NEAR[key]), st.sampled_from([math.inf, -1.0, 0.0]))
    return mostly(st.one_of(scalar, st.lists(scalar, min_size=9, max_size=11)),
                  st.one_of(st.lists(scalar, max_size=3), WILD), one_in=4)


@settings(FUZZ, max_examples=100)
@given(kind=mostly(st.sampled_from(KINDS), st.text(max_size=12)),
       dt=st.one_of(st.just(1e-3), st.just(1e-3), near(1e-3), WILD),
       n_joints=st.one_of(st.just(10), st.integers(1, 4), st.integers(-2, 0)),
       overrides=st.fixed_dictionaries(
           {}, optional={k: ctrl_value(k) for k in OVERRIDE_KEYS + ("type",)}),
       unknown=mostly(st.just({}), st.dictionaries(st.text(max_size=8), WILD, max_size=1)))
def test_controller_make_config(kind: str, dt: Any, n_joints: int,
                                overrides: dict[str, Any], unknown: dict[str, Any]) -> None:
    """make_config on random kinds, dt and overrides: a valid config or a ConfigError."""
    overrides = {**unknown, **overrides}
    try:
        with bounded():
            cfg = make_config(kind, dt=dt, n_joints=n_joints, overrides=overrides)
    except ConfigError as err:
        assert err.key.startswith(("controller.", "tuning.")), err.key
        assert "\n" not in str(err).strip()
    else:
        assert math.isfinite(cfg.dt) and cfg.dt > 0.0 and cfg.n_joints == n_joints
        for name in ("Kp", "Ki", "Kd", "tau_max"):
            values = getattr(cfg, name)
            assert len(values) == n_joints and all(v >= 0.0 for v in values)
        if isinstance(cfg, TDEiPIDConfig):
            assert all(math.isfinite(a) and a > 0.0 for a in cfg.alpha) and cfg.eps_steps >= 1
            assert 0.0 <= cfg.tde_window <= 0.1
        if isinstance(cfg, TDEiPIDESMCConfig):
            assert all(v > 0.0 for v in cfg.c + cfg.eta + cfg.delta)


PATHS = st.one_of(st.sampled_from(["plant.fmu", "/abs/p.fmu", "~/p.fmu", "~nosuchuser/p.fmu",
                                   "", " ", "sub/../x.csv", "a\\b"]), st.text(max_size=10))
PATTERNS = st.sampled_from(["q[{i}]", "x_{i}", "{i}", "q", "{j}", "{i}{", "{0}{i}", "{x}{i}",
                            "{i:>3}", "{i!r}"])
SCENARIO_KEYS: dict[str, dict[str, st.SearchStrategy[Any]]] = {
    "plant": {"fmu": PATHS, "model": st.sampled_from(MODELS + ("robot",)),
              "n_joints": st.one_of(st.integers(-1, 12), HUGE),
              "parameters": st.dictionaries(st.text(max_size=6), WILD, max_size=3),
              "position": PATTERNS, "velocity": PATTERNS, "acceleration": PATTERNS,
              "torque": PATTERNS, "base": st.sampled_from(BASES + ("free",)),
              "terrain": st.sampled_from(TERRAINS + ("ice",))},
    "reference": {"csv": PATHS},
    "controller": {k: ctrl_value(k) for k in OVERRIDE_KEYS + ("type",)},
    "master": {"step": near(1e-3), "stop_time": near(2.0),
               "algorithm": st.sampled_from(ALGORITHMS + ("newton",))},
    "disturbance": {"push_force": near(50.0), "push_time": near(1.0),
                    "push_duration": near(0.1), "noise_q": near(1e-3), "noise_ddq": near(0.1),
                    "seed": st.one_of(st.integers(-2, 2**40), HUGE),
                    "push_direction": st.lists(st.one_of(near(1.0), st.just(1e200)),
                                               min_size=2, max_size=4)},
    "output": {"dir": PATHS, "record": st.lists(st.text(max_size=8), max_size=3),
               "record_every": st.integers(-1, 5), "figures": st.booleans(),
               "animate": st.booleans()},
}


def section(name: str) -> st.SearchStrategy[Any]:
    """One scenario section: known keys near-valid or wild, sometimes an unknown key or junk."""
    if name == "gait":
        known = gait_mappings(python_only=False)
    elif name == "reference":
        known = st.fixed_dictionaries({"csv": mostly(PATHS, WILD, one_in=6)})
    else:
        known = st.fixed_dictionaries(
            {}, optional={k: mostly(v, WILD, one_in=6) for k, v in SCENARIO_KEYS[name].items()})
    return mostly(st.one_of(st.just({}), known), WILD, one_in=8)


DOCUMENTS = st.tuples(
    st.fixed_dictionaries({}, optional={name: section(name) for name in SECTIONS}),
    mostly(st.just({}), st.dictionaries(st.text(max_size=8), WILD, max_size=1), one_in=8),
).map(lambda parts: {**parts[1], **parts[0]})


def check_scenario_error(err: ConfigError, doc: Mapping[str, Any]) -> None:
    """The ConfigError names a section (or the document) and is one line."""
    head = err.key.split(".", 1)[0].split("[", 1)[0]
    assert head in SECTIONS or err.key in doc or head in doc or head in ("scenario", "tuning"), \
        err.key
    assert "\n" not in str(err).strip()


def check_scenario(sc: Any) -> None:
    """A loaded scenario satisfies its sections' stated constraints and is usable."""
    assert (sc.gait is None) != (sc.reference is None)
    if sc.gait is not None:
        check_gait(sc.gait)
    assert math.isfinite(sc.master.step) and sc.master.step > 0.0
    assert abs(math.hypot(*sc.disturbance.push_direction) - 1.0) < 1e-9
    assert sc.plant.n_joints >= 1 and sc.output.record_every >= 1
    for kind in ("position", "velocity", "acceleration", "torque"):
        assert isinstance(sc.plant.name(kind, 1), str)


@settings(FUZZ, max_examples=150)
@example(doc={"plant": {"fmu": "~nosuchuser/p.fmu"}})  # known inputs that broke the loader
@example(doc={"plant": {"position": "{x}{i}"}})
@example(doc={"disturbance": {"push_direction": [1e200, 0.0, 0.0]}})
@example(doc={"master": {"step": 10**400}})
@given(doc=DOCUMENTS)
def test_scenario_from_mapping(doc: dict[str, Any]) -> None:
    """scenario_from_mapping on random documents: a usable Scenario or a ConfigError."""
    try:
        with bounded():
            sc = scenario_from_mapping(doc)
    except ConfigError as err:
        check_scenario_error(err, doc)
    else:
        check_scenario(sc)


def toml_document(doc: Mapping[str, Any]) -> str:
    """TOML text of a document: top-level scalars first, then one [table] per mapping."""
    tables = {k: v for k, v in doc.items() if isinstance(v, dict)}
    lines = [f"{toml_value(k)} = {toml_value(v)}" for k, v in doc.items() if k not in tables]
    for name, table in tables.items():
        lines.append(f"[{toml_value(name)}]")
        lines += [f"{toml_value(k)} = {toml_value(v)}" for k, v in table.items()]
    return "\n".join(lines) + "\n"


def no_nulls(value: Any) -> bool:
    """Whether a value is representable in TOML (no None anywhere)."""
    if isinstance(value, dict):
        return all(no_nulls(v) for v in value.values())
    if isinstance(value, list):
        return all(no_nulls(v) for v in value)
    return value is not None


@settings(FUZZ, max_examples=100)
@given(doc=DOCUMENTS.filter(no_nulls))
def test_scenario_toml_file(doc: dict[str, Any]) -> None:
    """load_scenario on random TOML files: a usable Scenario or a ConfigError naming the file."""
    text = toml_document(doc)
    tomllib.loads(text)  # the input is real TOML
    with tempfile.TemporaryDirectory() as work:
        path = Path(work) / "scenario.toml"
        path.write_text(text, encoding="utf-8")
        try:
            with bounded():
                sc = load_scenario(path)
        except ConfigError as err:
            check_scenario_error(err, doc)
            assert str(err).startswith(str(path))
        else:
            check_scenario(sc)


@FUZZ
@example(text="[plant]\nn_joints = " + "[" * 1000 + "]" * 1000)
@example(text=b"\xff\xfe[plant]".decode("latin-1"))
@given(text=st.one_of(st.text(max_size=300), st.lists(st.sampled_from(
    ["[plant]", "[gait]", "[controller]", "[[master]]", "type = ", '"pid"', "step = 0",
     "n_joints = 2", "[reference]", "csv = 'x.csv'", "\n", "=", "{", "}", "[", "]", "'",
     "#", "inf", "-0.0", "1e999", "steps = -1"]), max_size=40).map("".join)))
def test_scenario_toml_garbage(text: str) -> None:
    """Arbitrary text as a scenario file: a Scenario or a ConfigError, never another error."""
    with tempfile.TemporaryDirectory() as work:
        path = Path(work) / "scenario.toml"
        path.write_text(text, encoding="utf-8")
        try:
            with bounded():
                sc = load_scenario(path)
            check_scenario(sc)
        except ConfigError as err:
            assert str(err).startswith(str(path)) and "\n" not in str(err).strip()


STAB_DEFAULTS = {f.name: f.default for f in dataclasses.fields(StabilizerConfig)}


@FUZZ
@example(table={"K1": 10**400})
@example(table={"bad\nkey": 1.0})
@given(table=st.fixed_dictionaries(
    {}, optional={k: mostly(near(v) if not isinstance(v, bool) else st.booleans(), WILD)
                  for k, v in STAB_DEFAULTS.items()}))
def test_stabilizer_from_mapping(table: dict[str, Any]) -> None:
    """StabilizerConfig.from_mapping (the [stabilizer] section): a config or a ConfigError."""
    try:
        with bounded():
            cfg = StabilizerConfig.from_mapping(table)
    except ConfigError as err:
        assert err.key.startswith("stabilizer") and "\n" not in str(err).strip()
    else:
        for name, default in STAB_DEFAULTS.items():
            value = getattr(cfg, name)
            if default is None:  # optional (K1, K2: None = derived from dcm_gain)
                assert value is None or type(value) is float, name
                continue
            assert type(value) is type(default) or (type(default) is float
                                                    and type(value) is float), name
            assert not isinstance(value, float) or math.isfinite(value), name


SWEEP_PATHS = st.one_of(st.sampled_from(["gait.steps", "plant.parameters.payload_mass",
                                         "controller.type", "disturbance.push_force",
                                         "master.step", "a..b", ".x", "x", "a.b."]),
                        st.text(max_size=10))
GRID_VALUES = st.one_of(
    st.lists(SCALARS, min_size=0, max_size=4),
    st.fixed_dictionaries({"start": st.one_of(near(0.0), HUGE), "stop": near(1.0),
                           "num": st.one_of(st.integers(-1, 6), st.just(10**12))}),
    WILD)
DISTRIBUTIONS = st.one_of(
    st.builds(lambda kind, a, b: {kind: [a, b]},
              st.sampled_from(["uniform", "normal", "integers", "choice", "beta"]),
              st.one_of(near(1.0), HUGE, st.just(-1e308)), st.one_of(near(5.0), st.just(1e300))),
    st.fixed_dictionaries({"normal": st.lists(near(1.0), max_size=3)},
                          optional={"min": near(0.0), "max": near(2.0)}),
    WILD)
SPECS = st.fixed_dictionaries({}, optional={
    "base": mostly(st.just("missing.toml"), PATHS),
    "results": st.sampled_from(["summary", "all", "none"]),
    "set": st.dictionaries(SWEEP_PATHS, WILD, max_size=2),
    "grid": st.dictionaries(SWEEP_PATHS, GRID_VALUES, max_size=2),
    "random": st.tuples(st.dictionaries(SWEEP_PATHS, DISTRIBUTIONS, max_size=2),
                        st.fixed_dictionaries({}, optional={
                            "count": st.one_of(st.integers(-1, 5), HUGE),
                            "seed": st.one_of(st.integers(-1, 5), HUGE)})).map(
        lambda parts: {**parts[0], **parts[1]}),
    "plot": st.dictionaries(st.sampled_from(["x", "group", "y"]), SWEEP_PATHS, max_size=2),
})


@settings(FUZZ, max_examples=150)
@example(spec={"grid": {"gait.steps": {"start": 0.0, "stop": 1.0, "num": 10**12}}})
@example(spec={"grid": {"gait.steps": {"start": 10**400, "stop": 1.0, "num": 2}}})
@example(spec={"base": "~nosuchuser/s.toml"})
@example(spec={"random": {"count": 2, "gait.steps": {"integers": [0, 1e300]}}})
@given(spec=SPECS)
def test_sweep_spec_from_mapping(spec: dict[str, Any]) -> None:
    """sweep_spec_from_mapping on random specs: a drawable spec or a ConfigError, quickly."""
    with tempfile.TemporaryDirectory() as work:
        try:
            with bounded():
                sweep = sweep_spec_from_mapping(spec, base_dir=Path(work))
                draws = [draw_column(d, sweep.seed, 3) for d in sweep.random]
        except ConfigError as err:
            assert "\n" not in str(err).strip()
        else:
            assert sweep.n_runs >= 1 and sweep.count >= 1
            assert all(len(column) == 3 for column in draws)

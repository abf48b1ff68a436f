"""The exported walk: valid SSP 1.0, refusals, and three masters that agree on it."""

from __future__ import annotations

import zipfile
from importlib import resources
from pathlib import Path

import numpy as np
import pytest
from lxml import etree

from confcheck import ConfigError
from orchestrator.cosim.ssp.load import run_ssp
from orchestrator.exo.scenario import run_scenario, scenario_from_mapping
from orchestrator.exo.ssp_export import export_ssp
from plant_fmu.outputs import N_REAL_OUTPUTS

STOP = 2.0  # [s] a short walk: start gait and the first swing
Q = [f"plant.q[{i}]" for i in range(1, 11)]


def _scenario(plant: Path, **sections: dict) -> object:
    data = {"plant": {"fmu": str(plant)}, "master": {"stop_time": STOP},
            "output": {"figures": False}}
    for k, v in sections.items():
        data.setdefault(k, {}).update(v)
    return scenario_from_mapping(data)


@pytest.fixture(scope="module")
def walk_ssp(tmp_path_factory, exo_fmu, controller_fmu_path) -> Path:
    out = tmp_path_factory.mktemp("ssp") / "walk.ssp"
    return export_ssp(_scenario(exo_fmu), out, controller_fmu=controller_fmu_path)


def _schema(name: str) -> etree.XMLSchema:
    base = resources.files("pyssp_standard") / "resources"
    return etree.XMLSchema(etree.parse(str(base / name)))


def test_export_is_valid_ssp_1_0(walk_ssp):
    """SystemStructure.ssd and both .ssv files validate against the normative SSP 1.0 XSDs;
    the SSD holds both components, all 49 connections and units."""
    ssd_schema = _schema("SystemStructureDescription.xsd")
    ssv_schema = _schema("SystemStructureParameterValues.xsd")
    with zipfile.ZipFile(walk_ssp) as zf:
        names = set(zf.namelist())
        assert {"SystemStructure.ssd", "resources/ExoPlant.fmu", "resources/ExoController.fmu",
                "resources/plant.ssv", "resources/controller.ssv"} <= names
        ssd = etree.fromstring(zf.read("SystemStructure.ssd"))
        assert ssd_schema.validate(ssd), ssd_schema.error_log
        for f in ("resources/plant.ssv", "resources/controller.ssv"):
            doc = etree.fromstring(zf.read(f))
            assert ssv_schema.validate(doc), ssv_schema.error_log
    ns = {"ssd": "http://ssp-standard.org/SSP1/SystemStructureDescription",
          "ssc": "http://ssp-standard.org/SSP1/SystemStructureCommon"}
    assert [c.get("name") for c in ssd.iterfind(".//ssd:Component", ns)] == ["controller",
                                                                             "plant"]
    # the 42 measured plant outputs the controller reads (INPUTS) and the 10 torques back
    assert len(ssd.findall(".//ssd:Connection", ns)) == 42 + 10
    assert {u.get("name") for u in ssd.iterfind("ssd:Units/ssc:Unit", ns)} >= {"rad", "N.m"}


@pytest.mark.parametrize(("section", "key", "value"), [
    ("disturbance", "push_force", 50.0), ("disturbance", "noise_q", 1e-4),
    ("disturbance", "noise_ddq", 0.1),
    ("controller", "tuning", str(Path(__file__).resolve().parents[3] / "examples" / "tuned.toml"))])
def test_what_ssp_cannot_express_is_refused(tmp_path, exo_fmu, controller_fmu_path,
                                            section, key, value):
    """A push, measurement noise or a tuning file the controller FMU does not carry is
    refused with a ConfigError naming it; nothing written."""
    out = tmp_path / "x.ssp"
    with pytest.raises(ConfigError, match=f"{section}.{key}"):
        export_ssp(_scenario(exo_fmu, **{section: {key: value}}), out,
                   controller_fmu=controller_fmu_path)
    assert not out.exists()


def test_controller_parameters_carry_the_plants_actuator_preset(walk_ssp):
    """The default walk's plant is harmonic-drive: controller.ssv names that preset (its
    packaged gains) and the preset's 1 kg.m2 reflected inertia per joint for the nominal
    model, as the in-process law has them."""
    from plant_fmu.actuators import PRESETS
    ns = {"ssv": "http://ssp-standard.org/SSP1/SystemStructureParameterValues"}
    with zipfile.ZipFile(walk_ssp) as zf:
        doc = etree.fromstring(zf.read("resources/controller.ssv"))
    values = {}
    for par in doc.iterfind(".//ssv:Parameter", ns):
        v = next(iter(par))
        values[par.get("name")] = v.get("value")
    assert values["actuators"] == "harmonic-drive"
    armature = PRESETS["harmonic-drive"]["armature"]
    assert [float(values[f"armature[{i}]"]) for i in range(1, 11)] == list(armature)


@pytest.mark.slow
def test_in_process_and_controller_fmu_walk_identically(exo_fmu, walk_ssp):
    """`exocosim run` (in-process controller) and the exported SSP (controller FMU) give the
    same joint angles and rates over a 2 s walk on the default harmonic-drive plant (to
    1e-9 rad; measured: bit-identical)."""
    sr = run_scenario(_scenario(exo_fmu))
    ssp = run_ssp(walk_ssp, record=Q + [f"plant.dq[{i}]" for i in range(1, 11)])
    assert sr.result.status == "completed" and ssp.status == "completed"
    a, b = sr.result.records, ssp.records
    np.testing.assert_array_equal(a["time"], b["time"])
    err = {name: float(np.max(np.abs(a[name] - b[name])))
           for name in Q + [f"plant.dq[{i}]" for i in range(1, 11)]}
    print(f"max |in-process - controller FMU|: q {max(err[n] for n in Q):.3g} rad, "
          f"dq {max(v for n, v in err.items() if n not in Q):.3g} rad/s")
    assert max(err.values()) <= 1e-9, err


@pytest.mark.slow
def test_libcosim_runs_the_export_like_our_jacobi_master(tmp_path, walk_ssp):
    """libcosim (CosimExecution.from_ssp_file, parallel fixed step) and our Jacobi master
    give the same plant outputs over 2 s (to 1e-9; measured: bit-identical)."""
    from libcosimpy.CosimExecution import CosimExecution
    from libcosimpy.CosimLogging import CosimLogLevel, log_output_level
    from libcosimpy.CosimObserver import CosimObserver

    log_output_level(CosimLogLevel.WARNING)

    from fmpy import read_model_description
    with zipfile.ZipFile(walk_ssp) as zf:
        md = read_model_description(zf.open("resources/ExoPlant.fmu"))
    outputs = [f"plant.{v.name}" for v in md.modelVariables
               if v.causality == "output" and v.type == "Real"]
    ours = run_ssp(walk_ssp, algorithm="jacobi", record=outputs)
    assert ours.status == "completed"
    unpacked = tmp_path / "walk"
    with zipfile.ZipFile(walk_ssp) as zf:
        zf.extractall(unpacked)  # our own archive
    execution = CosimExecution.from_ssp_file(ssp_path=str(unpacked))
    observer = CosimObserver.create_last_value()
    execution.add_observer(observer=observer)
    plant = next(s.index for s in execution.slave_infos() if s.name.decode() == "plant")
    refs = {v.name.decode(): v.reference for v in execution.slave_variables(plant)}
    names = [n for n in outputs if n[6:] in refs]
    vrs = [refs[n[6:]] for n in names]
    n_steps = round(STOP / 1e-3)
    got = np.empty((n_steps, len(vrs)))
    for k in range(n_steps):
        assert execution.step()
        got[k] = observer.last_real_values(plant, vrs)
    del execution
    want = np.column_stack([ours.records[n] for n in names])[1:]
    assert len(names) == N_REAL_OUTPUTS
    err = np.max(np.abs(got - want))
    print(f"max |libcosim - ours (jacobi)| over {len(names)} plant outputs: {err:.3g}")
    assert err <= 1e-9

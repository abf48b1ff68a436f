"""The built FMI 3.0 FMUs (ExoPlant3.fmu, ExoController3.fmu): validation, the array view of
the FMI 2 variables, our master against fmpy's ``simulate_fmu``, partial array binding (FMU
state and parameter errors: the parametrised tests of test_fmu.py)."""

from __future__ import annotations

import zipfile

import fmpy
import numpy as np
import pytest
from fmpy.validation import validate_fmu

from controller_fmu.variables import TABLE as CONTROLLER_TABLE
from fmukit.arrays import array_view
from orchestrator.cosim.fmu_component import FMUComponent
from orchestrator.cosim.single_fmu import simulate_single_fmu
from plant_fmu.fmu_variables import TABLE as PLANT_TABLE

from .test_fmu import _plant, _run_fmpy


@pytest.mark.parametrize("which", ["plant", "controller"])
def test_fmpy_validation_is_clean(plant3_fmu_path, controller3_fmu_path, which):
    """``fmpy validate`` finds no problem in either FMI 3.0 FMU."""
    path = plant3_fmu_path if which == "plant" else controller3_fmu_path
    assert validate_fmu(str(path)) == []
    md = fmpy.read_model_description(str(path))
    assert md.fmiVersion == "3.0" and md.coSimulation.canGetAndSetFMUstate
    assert md.coSimulation.canSerializeFMUstate


@pytest.mark.parametrize("which", ["plant", "controller"])
def test_variables_are_the_fmi2_table_as_arrays(plant3_fmu_path, controller3_fmu_path,
                                                plant_fmu_path, controller_fmu_path, which):
    """After ``time``, the FMI 3 variables are the table's declarations (arrays with one
    Dimension where FMI 2 has name[i]) with the same types, units and causalities, and
    expand to exactly the FMI 2 FMU's scalar names and start values."""
    path3, path2, table = ((plant3_fmu_path, plant_fmu_path, PLANT_TABLE) if which == "plant"
                           else (controller3_fmu_path, controller_fmu_path, CONTROLLER_TABLE))
    md3, md2 = (fmpy.read_model_description(str(p)) for p in (path3, path2))
    v3 = md3.modelVariables
    assert (v3[0].name, v3[0].causality, v3[0].valueReference) == ("time", "independent", 0)
    fmi3_type = {"Real": "Float64", "Integer": "Int32", "Boolean": "Boolean",
                 "String": "String"}
    for var, a in zip(v3[1:], array_view(table), strict=True):
        assert (var.name, var.type, var.causality, var.description) == (
            a.name, fmi3_type[a.type], a.causality, a.description)
        assert getattr(var, "unit", None) == a.unit
        assert [d.start for d in var.dimensions] == ([] if a.size is None else [a.size])
    with FMUComponent("three", path3) as c3, FMUComponent("two", path2) as c2:
        names3 = [n for n in c3.variables if n != "time"]
        assert names3 == [v.name for v in md2.modelVariables]
        for n in names3:
            a, b = c3.variables[n], c2.variables[n]
            assert (a.causality, a.type, a.unit, a.start) == (b.causality, b.type, b.unit,
                                                              b.start), n


def test_master_matches_fmpy_simulate_fmu(plant3_fmu_path):
    """0.3 s of ExoPlant3 with constant torques under our master equals fmpy's own
    ``simulate_fmu`` of the FMI 3 FMU, bit for bit."""
    start = {"tau": [2.0] + [0.0] * 9}
    ours = simulate_single_fmu(plant3_fmu_path, stop_time=0.3, step=1e-3,
                               start_values={"tau[1]": 2.0}, record=["q[*]", "zmp[*]"])
    assert ours.status == "completed"
    theirs = fmpy.simulate_fmu(str(plant3_fmu_path), stop_time=0.3, step_size=1e-3,
                               output_interval=1e-3, start_values=start,
                               output=["q", "zmp"])
    rec = ours.records
    got = np.column_stack([rec[f"fmu.q[{k}]"] for k in range(1, 11)])
    np.testing.assert_array_equal(got, theirs["q"])
    np.testing.assert_array_equal(rec["fmu.zmp[2]"], theirs["zmp"][:, 1])


def test_fmi3_outputs_equal_fmi2_outputs(plant3_fmu_path, plant_fmu_path):
    """The same 200 closed-loop PD steps through ExoPlant3 and ExoPlant give identical
    outputs (same plant class, same value stores: only the FMI binding differs)."""
    with _plant(plant3_fmu_path) as a:
        three, _ = _run_fmpy(a, 200)
    with _plant(plant_fmu_path) as b:
        two, _ = _run_fmpy(b, 200)
    np.testing.assert_array_equal(three, two)


def test_partial_array_binding_keeps_the_other_elements(plant3_fmu_path, plant_fmu_path):
    """Binding only tau[2] (an element of the FMI 3 array tau) with q0[2] changed sends the
    other elements' start values and gives the FMI 2 FMU's outputs."""
    runs = []
    for path in (plant3_fmu_path, plant_fmu_path):
        with FMUComponent("plant", path) as c:
            c.bind(["tau[2]"], ["q[2]", "contact_left"])
            c.setup(0.0, None)
            c.set_start({"q0[2]": 0.05})
            c.initialize()
            out = []
            for k in range(100):
                c.u[0] = 5.0
                c.write_inputs()
                c.do_step(k * 1e-3, 1e-3)
                c.read_outputs()
                out.append(c.y.copy())
            runs.append(np.array(out))
    np.testing.assert_array_equal(runs[0], runs[1])


def test_controller_fmu3_matches_controller_fmu2(controller3_fmu_path, controller_fmu_path):
    """20 ms of ExoController3 and ExoController under our master with the same constant
    inputs give identical torques."""
    res = [simulate_single_fmu(p, stop_time=0.02, step=1e-3, record=["tau[*]"])
           for p in (controller3_fmu_path, controller_fmu_path)]
    assert [r.status for r in res] == ["completed", "completed"]
    for k in range(1, 11):
        np.testing.assert_array_equal(res[0].records[f"fmu.tau[{k}]"],
                                      res[1].records[f"fmu.tau[{k}]"])


def test_archive_holds_the_fmi3_binary_and_sources_stamp(plant3_fmu_path):
    """The FMI 3 archive has its binary under binaries/x86_64-linux/ and the kit's source
    stamp; the slave script is the generated one."""
    with zipfile.ZipFile(plant3_fmu_path) as z:
        names = set(z.namelist())
    assert "binaries/x86_64-linux/ExoPlant3.so" in names
    assert "resources/fmukit_stamp.txt" in names
    assert "resources/exocosim_exoplant_slave3.py" in names


_SEQUENCE = """
import sys
from orchestrator.cosim.fmu_component import FMUComponent
for path in sys.argv[1:]:
    with FMUComponent("plant", path) as c:
        c.bind(["tau[1]"], ["q[2]"])
        c.setup(0.0, None)
        c.initialize()
        c.write_inputs()
        c.do_step(0.0, 1e-3)
        c.read_outputs()
        print(repr(float(c.y[0])))
"""


def test_one_process_loads_both_versions_one_after_the_other(plant_fmu_path, plant3_fmu_path,
                                                             tmp_path):
    """A process whose only copies of plant_fmu and fmukit are the FMUs' own (freed and
    deleted after each run) loads ExoPlant.fmu then ExoPlant3.fmu and the reverse: the
    slave script re-imports packages imported from deleted resources; outputs agree."""
    import os
    import site
    import subprocess
    import sys
    from pathlib import Path

    import orchestrator

    root = Path(orchestrator.__file__).resolve().parents[1]
    only = tmp_path / "path"
    only.mkdir()
    for pkg in ("orchestrator", "confcheck"):  # the engine, not the FMUs' packages
        (only / pkg).symlink_to(root / pkg)
    env = {**os.environ, "PYTHONPATH": os.pathsep.join([str(only), *site.getsitepackages()])}
    outs = []
    for order in ((plant_fmu_path, plant3_fmu_path), (plant3_fmu_path, plant_fmu_path)):
        r = subprocess.run([sys.executable, "-S", "-c", _SEQUENCE, *map(str, order)],
                           env=env, cwd=tmp_path, capture_output=True, text=True, check=False,
                           timeout=300)
        assert r.returncode == 0, r.stderr[-2000:]
        outs.append(r.stdout.split())
    assert len(set(outs[0] + outs[1])) == 1 and len(outs[0]) == 2

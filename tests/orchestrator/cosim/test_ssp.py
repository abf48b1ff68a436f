"""SSP 1.0 import: a hand-written archive runs and matches a direct computation; bad
archives fail with one line before any step."""

from __future__ import annotations

import math
import zipfile
from pathlib import Path

import numpy as np
import pytest

from orchestrator.cli import main
from orchestrator.cosim.fmu_archive import FMUArchiveError
from orchestrator.cosim.ssp.errors import SSPError
from orchestrator.cosim.ssp.load import load_ssp, run_ssp

NS = ('xmlns:ssd="http://ssp-standard.org/SSP1/SystemStructureDescription" '
      'xmlns:ssc="http://ssp-standard.org/SSP1/SystemStructureCommon" '
      'xmlns:ssv="http://ssp-standard.org/SSP1/SystemStructureParameterValues" '
      'xmlns:osp="http://opensimulationplatform.com/SSP/OSPAnnotations"')


def _component(name: str, fmu: str, connectors: list[tuple[str, str]], binding: str) -> str:
    conns = "".join(f'<ssd:Connector name="{n}" kind="{k}"><ssc:Real/></ssd:Connector>'
                    for n, k in connectors)
    return (f'<ssd:Component name="{name}" source="resources/{fmu}.fmu">'
            f"<ssd:Connectors>{conns}</ssd:Connectors>{binding}</ssd:Component>")


def _ssd(components: str, connections: list[tuple[str, str, str, str]], *,
         version: str = "1.0", step: float = 0.01, stop: float = 1.0) -> str:
    conns = "".join(f'<ssd:Connection startElement="{a}" startConnector="{b}" '
                    f'endElement="{c}" endConnector="{d}"/>' for a, b, c, d in connections)
    return (f'<?xml version="1.0" encoding="UTF-8"?>'
            f'<ssd:SystemStructureDescription {NS} version="{version}" name="chain">'
            f'<ssd:System name="chain"><ssd:Elements>{components}</ssd:Elements>'
            f"<ssd:Connections>{conns}</ssd:Connections></ssd:System>"
            f'<ssd:DefaultExperiment startTime="0.0" stopTime="{stop}"><ssd:Annotations>'
            f'<ssc:Annotation type="com.opensimulationplatform"><osp:Algorithm>'
            f'<osp:FixedStepAlgorithm baseStepSize="{step}"/></osp:Algorithm></ssc:Annotation>'
            f"</ssd:Annotations></ssd:DefaultExperiment></ssd:SystemStructureDescription>")


def _ssv(values: dict[str, float]) -> str:
    params = "".join(f'<ssv:Parameter name="{k}"><ssv:Real value="{v!r}"/></ssv:Parameter>'
                     for k, v in values.items())
    return (f'<ssv:ParameterSet {NS} version="1.0" name="p"><ssv:Parameters>{params}'
            f"</ssv:Parameters></ssv:ParameterSet>")


def _archive(path: Path, ssd: str, files: dict[str, bytes | str]) -> Path:
    with zipfile.ZipFile(path, "w") as zf:
        zf.writestr("SystemStructure.ssd", ssd)
        for name, data in files.items():
            zf.writestr(name, data)
    return path


def _chain(tmp_path: Path, test_fmus: dict[str, Path], **kw: object) -> Path:
    """oscillator.s -> gain.u, gain.y -> integrator.u; parameters in .ssv files and inline."""
    inline = ('<ssd:ParameterBindings><ssd:ParameterBinding><ssd:ParameterValues>'
              + _ssv({"k": 0.5}).replace(f" {NS}", "") + "</ssd:ParameterValues>"
              "</ssd:ParameterBinding></ssd:ParameterBindings>")
    comps = (_component("osc", "Oscillator", [("s", "output"), ("c", "output")],
                        '<ssd:ParameterBindings><ssd:ParameterBinding '
                        'source="resources/osc.ssv"/></ssd:ParameterBindings>')
             + _component("gain", "Gain", [("u", "input"), ("y", "output")], inline)
             + _component("integrator", "Integrator", [("u", "input"), ("x", "output")],
                          '<ssd:ParameterBindings><ssd:ParameterBinding '
                          'source="resources/int.ssv"/></ssd:ParameterBindings>'))
    conns = kw.pop("connections", [("osc", "s", "gain", "u"), ("gain", "y", "integrator", "u")])
    files: dict[str, bytes | str] = {f"resources/{n}.fmu": test_fmus[n].read_bytes()
                                     for n in ("Oscillator", "Gain", "Integrator")}
    files["resources/osc.ssv"] = _ssv({"amplitude": 2.0, "omega": 3.0})
    files["resources/int.ssv"] = _ssv({"x0": 1.0})
    files.update(kw.pop("files", {}))  # type: ignore[arg-type]
    return _archive(tmp_path / "chain.ssp", _ssd(comps, conns, **kw), files)  # type: ignore[arg-type]


def test_hand_written_ssp_matches_direct_computation(tmp_path, test_fmus):
    """Gauss-Seidel over osc -> gain -> integrator: x_n = x0 + h Σ_{j<=n} k A sin(ω t_j)."""
    result = run_ssp(_chain(tmp_path, test_fmus))
    assert result.status == "completed"
    rec = result.records
    h, n = 0.01, 100
    t = np.arange(n + 1) * h
    assert np.array_equal(rec["time"], t)
    expected = 1.0 + h * np.concatenate([[0.0], np.cumsum(0.5 * 2.0 * np.sin(3.0 * t[1:]))])
    np.testing.assert_allclose(rec["integrator.x"], expected, rtol=0, atol=1e-12)
    np.testing.assert_allclose(rec["osc.s"][1:], 2.0 * np.sin(3.0 * t[1:]), atol=1e-12)


def test_jacobi_delays_each_link_by_one_step(tmp_path, test_fmus):
    """Jacobi: the integrator sees k A sin(ω t_{j-1}) one tick later than under Gauss-Seidel."""
    result = run_ssp(_chain(tmp_path, test_fmus), algorithm="jacobi")
    h, t = 0.01, np.arange(101) * 0.01
    u = np.zeros(101)  # input of the integrator over step j (from t_j to t_{j+1})
    u[2:] = 0.5 * 2.0 * np.sin(3.0 * t[1:-1])
    expected = 1.0 + h * np.concatenate([[0.0], np.cumsum(u[:-1])])
    np.testing.assert_allclose(result.records["integrator.x"], expected, atol=1e-12)


@pytest.mark.parametrize(("case", "needle"), [
    ("missing", "resource 'resources/Gain.fmu' is missing"),
    ("connector", "unknown connector 'v' of component 'gain'"),
    ("cycle", "algebraic loop"),
    ("ssp2", "SSP version '2.0'"),
    ("fmi3", "neither CoSimulation nor ModelExchange declared"),  # a bad FMI 3 FMU
    ("zipslip", "'..' path component"),
])
def test_bad_ssp_is_one_line_error_before_any_step(tmp_path, test_fmus, capsys, case, needle):
    """Each defect ends `exocosim simulate` with status 1 and one line naming it."""
    if case == "missing":
        path = _chain(tmp_path, test_fmus)
        with zipfile.ZipFile(path) as zin, zipfile.ZipFile(tmp_path / "m.ssp", "w") as zout:
            for info in zin.infolist():
                if info.filename != "resources/Gain.fmu":
                    zout.writestr(info, zin.read(info))
        path = tmp_path / "m.ssp"
    elif case == "connector":
        path = _chain(tmp_path, test_fmus, connections=[("osc", "s", "gain", "v")])
    elif case == "cycle":  # pythonfmu declares y depending on every input
        comps = (_component("g1", "Gain", [("u", "input"), ("y", "output")], "")
                 + _component("g2", "Gain", [("u", "input"), ("y", "output")], ""))
        path = _archive(tmp_path / "c.ssp", _ssd(comps, [("g1", "y", "g2", "u"),
                                                         ("g2", "y", "g1", "u")]),
                        {"resources/Gain.fmu": test_fmus["Gain"].read_bytes()})
    elif case == "ssp2":
        path = _chain(tmp_path, test_fmus, version="2.0")
    elif case == "fmi3":
        fake = tmp_path / "fake.fmu"
        with zipfile.ZipFile(fake, "w") as zf:
            zf.writestr("modelDescription.xml", '<?xml version="1.0"?><fmiModelDescription '
                        'fmiVersion="3.0" modelName="G" instantiationToken="x"/>')
        path = _chain(tmp_path, test_fmus,
                      files={"resources/Gain.fmu": fake.read_bytes()})
    else:
        path = _chain(tmp_path, test_fmus, files={"../evil.txt": "x"})
    status = main(["simulate", str(path), "--out", str(tmp_path / "out")])
    err = capsys.readouterr().err.strip()
    assert status == 1
    assert len(err.splitlines()) == 1 and needle in err, err
    assert not (tmp_path / "out").exists()  # nothing ran, nothing written
    with pytest.raises((SSPError, FMUArchiveError)):
        load_ssp(path)


def test_cli_runs_ssp_and_writes_results(tmp_path, test_fmus):
    """`exocosim run --ssp` writes results.csv with every output and a completed summary."""
    path = _chain(tmp_path, test_fmus)
    assert main(["run", "--ssp", str(path), "--out", str(tmp_path / "o")]) == 0
    text = (tmp_path / "o" / "results.csv").read_text()
    assert "integrator.x" in text.splitlines()[0]
    assert '"completed"' in (tmp_path / "o" / "summary.json").read_text()
    assert math.isfinite(float(text.splitlines()[-1].split(",")[0]))


def test_ssp_error_pickles_with_its_problems():
    """SSPError survives pickling (errors cross process boundaries) with path and problems."""
    import pickle
    e = SSPError("a.ssp", ["first", "second"])
    back = pickle.loads(pickle.dumps(e))
    assert type(back) is SSPError and str(back) == str(e) == "a.ssp: first (and 1 more problem)"
    assert vars(back) == vars(e)

"""SSP archives holding the FMI 3.0 FMUs (ExoPlant3, ExoController3): a valid SSP 1.0 export
that exocosim runs exactly like the FMI 2.0 export."""

from __future__ import annotations

import zipfile
from pathlib import Path

import pytest
from lxml import etree

from orchestrator.cosim.ssp.load import run_ssp
from orchestrator.exo.ssp_export import export_ssp

from .test_ssp_exo import _scenario, _schema

NS = {"ssd": "http://ssp-standard.org/SSP1/SystemStructureDescription",
      "ssc": "http://ssp-standard.org/SSP1/SystemStructureCommon"}


@pytest.fixture(scope="module")
def walks(tmp_path_factory, exo_fmu, plant3_fmu_path, controller_fmu_path,
          controller3_fmu_path) -> dict[int, Path]:
    """The default walk exported with the FMI 2 and with the FMI 3 FMUs."""
    out = tmp_path_factory.mktemp("ssp3")
    return {2: export_ssp(_scenario(exo_fmu), out / "walk2.ssp",
                          controller_fmu=controller_fmu_path),
            3: export_ssp(_scenario(plant3_fmu_path), out / "walk3.ssp",
                          controller_fmu=controller3_fmu_path)}


def test_fmi3_export_is_valid_ssp_1_0(walks):
    """The FMI 3 export validates against the SSP 1.0 XSD; its connectors are the arrays'
    element names (q[1] …) of type Real, the same 49 connections as the FMI 2 export."""
    with zipfile.ZipFile(walks[3]) as zf:
        assert {"resources/ExoPlant3.fmu", "resources/ExoController3.fmu"} <= set(zf.namelist())
        ssd = etree.fromstring(zf.read("SystemStructure.ssd"))
    with zipfile.ZipFile(walks[2]) as zf:
        ssd2 = etree.fromstring(zf.read("SystemStructure.ssd"))
    schema = _schema("SystemStructureDescription.xsd")
    assert schema.validate(ssd), schema.error_log
    conns = [(c.get("startConnector"), c.get("endConnector"))
             for c in ssd.iterfind(".//ssd:Connection", NS)]
    assert conns == [(c.get("startConnector"), c.get("endConnector"))
                     for c in ssd2.iterfind(".//ssd:Connection", NS)]
    assert len(conns) == 42 + 10 and ("q[1]", "q[1]") in conns
    q1 = ssd.find(".//ssd:Component[@name='plant']/ssd:Connectors/ssd:Connector[@name='q[1]']",
                  NS)
    assert q1 is not None and q1.find("ssc:Real", NS).get("unit") == "rad"


@pytest.mark.slow
def test_fmi3_ssp_walks_like_fmi2_ssp(walks):
    """`exocosim run --ssp` of the FMI 3 export equals the FMI 2 export's run over the 2 s
    walk, bit for bit (every recorded column)."""
    a, b = run_ssp(walks[2]), run_ssp(walks[3])
    assert a.status == b.status == "completed"
    assert a.records.dtype.names == b.records.dtype.names
    for name in a.records.dtype.names:
        assert (a.records[name] == b.records[name]).all(), name

"""The system files are SSP 1.0 as the standard writes them, so other SSP tools open them: every
examples/**/*.ssd validates against the SSP 1.0 XML schema shipped with FMPy, the .ssp archives that
`cargo xtask fmu` writes to target/ssp/ are read (and schema-validated) by FMPy's SSP reader, and cosim
runs an archive as it runs the .ssd (issue 4, item 2)."""
import os
import pathlib
import subprocess

import pytest
from lxml import etree
from fmpy.ssp.ssd import read_ssd, validate_tree

from conftest import ROOT

COSIM = os.environ.get("COSIM_BIN", str(ROOT / "target" / "release" / "cosim"))
SSDS = sorted((ROOT / "examples").rglob("*.ssd"))
SSPS = sorted((ROOT / "target" / "ssp").glob("*.ssp"))


@pytest.mark.parametrize("path", SSDS, ids=lambda p: str(p.relative_to(ROOT)))
def test_ssd_validates_against_the_ssp_schema(path):
    validate_tree(etree.parse(str(path)).getroot(), "SystemStructureDescription.xsd")


def test_the_five_scenarios_are_packed():
    names = {p.stem for p in SSPS}
    assert {"calm-disconnect", "waves-2m", "waves-2m-current", "waves-3.5m", "calm-disconnect-arv"} <= names


@pytest.mark.parametrize("path", SSPS, ids=lambda p: p.name)
def test_ssp_archive_is_read_by_fmpy(path):
    ssd = read_ssd(str(path), validate=True)
    assert {c.name for c in ssd.system.elements} == {"riser", "tensioner"}
    assert len(ssd.system.connections) >= 6


def test_cosim_runs_an_ssp_archive(tmp_path):
    ssp = ROOT / "target" / "ssp" / "calm-disconnect.ssp"
    subprocess.run([COSIM, "run", str(ssp), "--stop", "1", "--output", str(tmp_path), "--quiet"], check=True, cwd=tmp_path)
    assert (tmp_path / "results.csv").read_text().count("\n") == 1 + 1001  # header + t = 0 ... 1 at 1 ms


def _parameters(component):
    """(name, type, value) of a component's inline parameter values, in file order."""
    return [(p.name, p.type, p.value) for b in component.parameterBindings
            for s in b.parameterValues for p in s.parameters]


@pytest.mark.parametrize("path", SSPS, ids=lambda p: p.name)
def test_no_connection_ends_at_a_parameter_and_the_static_tension_is_in_the_parameter_set(path, tmp_path):
    """Issue 8: libcosim refuses a connection into a parameter and OMSimulator and ecos set it again at
    every step, so the static tension is not a connection. The riser's parameter set holds it: the
    tensioner's cylinder.force_start as FMPy computes it from the tensioner FMU with the scenario's
    tensioner parameters, to the bit."""
    from fmpy import read_model_description, extract
    from fmpy.fmi2 import FMU2Slave

    ssd = read_ssd(str(path), validate=True)
    comps = {c.name: c for c in ssd.system.elements}
    fmus = {"riser": ROOT / "target" / "fmu" / "riser_platform.fmu", "tensioner": ROOT / "target" / "fmu" / "dat_tensioner.fmu"}
    mds = {n: read_model_description(str(f)) for n, f in fmus.items()}
    causality = {n: {v.name: v.causality for v in md.modelVariables} for n, md in mds.items()}
    for c in ssd.system.connections:
        assert causality[c.endElement][c.endConnector] == "input", f"{c.startElement}.{c.startConnector} -> {c.endElement}.{c.endConnector}"
    given = {n: v for n, t, v in _parameters(comps["riser"])}
    assert "winch.tension_start" in given

    md = mds["tensioner"]
    vrs = {v.name: v for v in md.modelVariables}
    unzipped = extract(str(fmus["tensioner"]), unzipdir=str(tmp_path / "t"))
    fmu = FMU2Slave(guid=md.guid, unzipDirectory=unzipped, modelIdentifier=md.coSimulation.modelIdentifier, instanceName="t")
    fmu.instantiate()
    fmu.setupExperiment()
    for name, ty, value in _parameters(comps["tensioner"]):
        vr = [vrs[name].valueReference]
        if ty == "Real":
            fmu.setReal(vr, [float(value)])
        elif ty == "Integer":
            fmu.setInteger(vr, [int(value)])
        elif ty == "Boolean":
            fmu.setBoolean(vr, [value in ("true", "1", True)])
    fmu.enterInitializationMode()
    force_start = fmu.getReal([vrs["cylinder.force_start"].valueReference])[0]
    fmu.exitInitializationMode()
    fmu.terminate()
    fmu.freeInstance()
    assert float(given["winch.tension_start"]) == force_start

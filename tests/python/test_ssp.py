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
    subprocess.run([COSIM, "run", str(ssp), "--stop", "-7", "--output", str(tmp_path), "--quiet"], check=True, cwd=tmp_path)
    assert (tmp_path / "results.csv").read_text().count("\n") == 1 + 1001  # header + t = -8 ... -7 at 1 ms

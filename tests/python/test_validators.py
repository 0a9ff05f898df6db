"""A second validator besides FMPy: FMU Manipulation Toolbox's `fmutool -check` (XSD conformity of
modelDescription.xml against the FMI 2.0 schema, plus semantic checks) accepts every FMU the
project ships (one committed modelDescription/<id>.xml each)."""
import os
import pathlib
import subprocess
import sys

import pytest

from conftest import fmu_path

FMUTOOL = os.path.join(os.path.dirname(sys.executable), "fmutool")


SHIPPED = sorted(p.stem for p in (pathlib.Path(__file__).resolve().parents[2] / "modelDescription").glob("*.xml"))


@pytest.mark.parametrize("name", SHIPPED)
def test_fmutool_check_reports_no_problem(name, tmp_path):
    r = subprocess.run([FMUTOOL, "-input", fmu_path(name), "-check"], capture_output=True, text=True, cwd=tmp_path)
    out = r.stdout + r.stderr
    assert r.returncode == 0, out
    assert "seems to be compliant with FMI-2.0" in out, out
    assert "No semantic error" in out, out
    assert "ERROR" not in out.upper().replace("NO SEMANTIC ERROR", ""), out

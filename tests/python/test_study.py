"""The coupling study's generator (tools/study/study.py, `cargo xtask study`) is not run in CI: it takes
some 5 minutes. What broke it unnoticed is checked here in a second.

Regression (issue 8): the study runs private copies of the scenario files, pointed at a snapshot of
the FMUs; when the system files gained `<cosim:Plots source="plots/...">`, a path relative to the
system file, the copies no longer found it, every study run failed, and docs/coupling-study.md stayed
at a model from before issue 10. Each copy must now pass `cosim check`, and the study's time axis
must be the scenarios' (DefaultExperiment and disconnect.time of examples/calm-disconnect.ssd).
"""
import os
import subprocess
import sys
import xml.etree.ElementTree as ET

from conftest import ROOT

COSIM = os.environ.get("COSIM_BIN", str(ROOT / "target" / "release" / "cosim"))
sys.path.insert(0, str(ROOT / "tools" / "study"))
import study  # noqa: E402


def test_the_studys_copies_of_the_system_files_pass_cosim_check(tmp_path):
    study.snapshot(tmp_path)
    assert len(study.SNAPSHOT) == 4, study.SNAPSHOT
    for (scenario, direction), path in study.SNAPSHOT.items():
        r = subprocess.run([COSIM, "check", str(path)], capture_output=True, text=True)
        assert r.returncode == 0, f"{scenario} {direction}: {r.stderr}"


def test_the_study_uses_the_scenarios_time_axis():
    root = ET.parse(ROOT / "examples" / "calm-disconnect.ssd").getroot()
    ns = "{http://ssp-standard.org/SSP1/SystemStructureDescription}"
    ex = root.find(f"{ns}DefaultExperiment")
    assert (study.T_START, study.T_STOP) == (float(ex.get("startTime")), float(ex.get("stopTime")))
    t_disconnect = [p for p in root.iter("{http://ssp-standard.org/SSP1/SystemStructureParameterValues}Parameter")
                    if p.get("name") == "disconnect.time"]
    assert len(t_disconnect) == 1
    assert study.T_DISCONNECT == float(t_disconnect[0][0].get("value"))

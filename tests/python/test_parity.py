"""Parity of `cosim run` with an independent Python master over FMPy's FMU2Slave (pymaster.py).

Both run riser_platform + dat_tensioner with the paper's Gauss-Seidel scheme (riser first, the
tensioner one exchange behind, zero-order hold), the same initialisation (parameter link
tensioner.cylinder.force_start -> riser.winch.tension_start in initialisation mode, connections
propagated before exitInitializationMode) and the parameters of examples/calm-disconnect.ssd,
over [0, 38] s at 1 ms: the LMRP is released at 28 s, so the comparison covers the recoil and
the first end-stop hits.

The two masters make the same FMI calls with the same values (including communicationStepSize = h
exactly, not a difference of rounded times), so the results agree bit for bit in practice, i.e. to
round-off. Norm: for each recorded variable, max_t |cosim - fmpy| / max_t |fmpy| (a relative
max norm, scaled by the signal's peak so that signals crossing zero are handled); it must be
<= 1e-9. The margin above round-off (1e-16 per operation) allows for the recoil's sensitivity
(end-stop contacts with k = 1e9 N/m amplify round-off differences over thousands of steps).
"""
import csv
import os
import pathlib
import subprocess
import sys
import xml.etree.ElementTree as ET

import numpy as np

sys.path.insert(0, str(pathlib.Path(__file__).resolve().parent))
from conftest import FMU_DIR, ROOT  # noqa: E402
import pymaster  # noqa: E402

SSD = ROOT / "examples" / "calm-disconnect.ssd"
NS = {
    "ssd": "http://ssp-standard.org/SSP1/SystemStructureDescription",
    "ssv": "http://ssp-standard.org/SSP1/SystemStructureParameterValues",
}
RECORD = [
    "riser.winch.tension",
    "riser.platform.heave",
    "riser.lmrp.z",
    "riser.riser.top_tension",
    "tensioner.piston.stroke",
    "tensioner.piston.velocity",
    "tensioner.hpv.p",
    "tensioner.lpv.p",
]
STOP = 38.0


def ssd_parameters(path):
    """Component name -> {variable: value} from the inline ssv:ParameterSets of an SSD."""
    root = ET.parse(path).getroot()
    out = {}
    for comp in root.iter(f"{{{NS['ssd']}}}Component"):
        vals = {}
        for p in comp.iter(f"{{{NS['ssv']}}}Parameter"):
            el = list(p)[0]
            tag = el.tag.split("}")[1]
            v = el.get("value")
            vals[p.get("name")] = {"Real": float, "Integer": int, "Boolean": lambda s: s == "true"}[tag](v)
        out[comp.get("name")] = vals
    return out


def cosim_bin():
    b = os.environ.get("COSIM_BIN", str(ROOT / "target" / "release" / "cosim"))
    assert pathlib.Path(b).exists(), f"{b} not found: build it with cargo build --release -p cosim"
    return b


def test_cosim_matches_fmpy_master(tmp_path):
    params = ssd_parameters(SSD)
    names, ref = pymaster.run(str(FMU_DIR), params["riser"], params["tensioner"], start=0.0, stop=STOP, step=1e-3, record=RECORD)
    out = tmp_path / "cosim"
    subprocess.run(
        [cosim_bin(), "run", str(SSD), "--output", str(out), "--stop", str(STOP), "--quiet", "--vars", ",".join(RECORD)],
        check=True,
    )
    with open(out / "results.csv") as f:
        rows = list(csv.reader(f))
    header = rows[0]
    data = np.array([[float(x) for x in r] for r in rows[1:]])
    assert data.shape[0] == ref.shape[0], (data.shape, ref.shape)
    np.testing.assert_array_equal(data[:, 0], ref[:, 0])
    worst = {}
    for k, name in enumerate(names[1:], start=1):
        col = data[:, header.index(name)]
        scale = np.max(np.abs(ref[:, k]))
        worst[name] = np.max(np.abs(col - ref[:, k])) / scale if scale > 0 else np.max(np.abs(col))
    print("relative max-norm differences:", worst)
    bad = {n: e for n, e in worst.items() if not e <= 1e-9}
    assert not bad, f"cosim and the FMPy master differ: {bad}"

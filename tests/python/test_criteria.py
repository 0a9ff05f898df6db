"""The acceptance criteria of the shipped scenarios (docs/validation.md, "Acceptance criteria"; issue 10,
deliverable 6), as `cosim run` writes them to run.json.

Each criterion's value is recomputed here from results.csv (recorded at every communication point, so
the criterion and the recorder see the same points) by an independent reading of the criterion's
definition in the system file; the verdicts the issue asks for are asserted on top: waves-3.5m fails the
LMRP-BOP clearance and the compression while connected, the calm disconnect passes both.
"""
import json
import os
import subprocess
import xml.etree.ElementTree as ET

import numpy as np
import pytest

from conftest import ROOT

COSIM = os.environ.get("COSIM_BIN", str(ROOT / "target" / "release" / "cosim"))
NS = "{urn:org.riser-cosim:master}"


@pytest.fixture(scope="module")
def run():
    cache = {}

    def get(name, tmp):
        if name not in cache:
            out = tmp / name
            subprocess.run([COSIM, "run", str(ROOT / "examples" / f"{name}.ssd"), "--output", str(out), "--quiet"],
                           check=True, cwd=ROOT)
            d = np.genfromtxt(out / "results.csv", delimiter=",", names=True, deletechars="")
            cache[name] = (d, json.loads((out / "run.json").read_text()))
        return cache[name]

    return get


def declared(name):
    """The <cosim:Criterion> elements of a scenario, by name."""
    root = ET.parse(ROOT / "examples" / f"{name}.ssd").getroot()
    return {c.get("name"): c.attrib for c in root.iter(NS + "Criterion")}


def recompute(d, c):
    """The statistic of criterion `c` (its attributes) over the recorded rows: (value, time)."""
    t = d["time"]
    x = d[c["variable"]].astype(float)
    window = (t >= float(c.get("from", "-inf"))) & (t <= float(c.get("until", "inf")))
    if "while" in c:
        w = c["while"]
        negate = w.startswith("not ")
        cond = d[w[4:] if negate else w] > 0.5
        cond = ~cond if negate else cond
        window &= cond
        if "after" in c:
            # seconds since the condition last became true
            since = np.full(len(t), np.nan)
            start = np.nan
            for k in range(len(t)):
                start = (t[k] if np.isnan(start) else start) if cond[k] else np.nan
                since[k] = t[k] - start
            window &= since >= float(c["after"])
    idx = np.flatnonzero(window)
    s = c["statistic"]
    if s == "min":
        k = idx[np.argmin(x[idx])]
    elif s == "max":
        k = idx[np.argmax(x[idx])]
    elif s == "maxAbs":
        k = idx[np.argmax(np.abs(x[idx]))]
        return abs(x[k]), t[k]
    elif s == "mean":
        return float(np.mean(x[idx])), None
    elif s == "final":
        k = idx[-1]
    elif s == "increase":
        rises = np.diff(x)[idx[idx > 0] - 1]
        return float(np.sum(rises[rises > 0])), None
    return x[k], t[k]


@pytest.mark.parametrize("name", ["calm-disconnect", "waves-3.5m"])
def test_run_json_criteria_agree_with_the_results(run, tmp_path_factory, name):
    d, rec = run(name, tmp_path_factory.mktemp("criteria"))
    decl = declared(name)
    got = {c["name"]: c for c in rec["criteria"]}
    assert set(got) == set(decl) and len(decl) >= 6, "every declared criterion is reported"
    assert rec["criteria_complete"] is True
    for n, c in decl.items():
        value, time = recompute(d, c)
        r = got[n]
        # the CSV prints 17 significant digits: the same numbers
        assert r["value"] == pytest.approx(value, rel=1e-12, abs=1e-12), n
        if time is not None:
            assert r["time"] == pytest.approx(time, abs=1e-9), n
        limit = float(c["limit"])
        ok = value >= limit if c["sense"] == "atLeast" else value <= limit
        assert r["pass"] is bool(ok), n
        assert r["reference"] == c["reference"]


def test_waves_3_5m_fails_clearance_and_compression_calm_passes(run, tmp_path_factory):
    tmp = tmp_path_factory.mktemp("verdicts")
    _, w35 = run("waves-3.5m", tmp)
    _, calm = run("calm-disconnect", tmp)
    v35 = {c["name"]: c for c in w35["criteria"]}
    vcalm = {c["name"]: c for c in calm["criteria"]}
    for n in ["LMRP–BOP no re-contact", "top compression while connected"]:
        assert v35[n]["pass"] is False, v35[n]
        assert vcalm[n]["pass"] is True, vcalm[n]
    # the LMRP comes back onto the BOP after the release, and the compression beats the Euler load
    t_disconnect = 28.0  # examples/waves-3.5m.ssd, disconnect.time
    assert v35["LMRP–BOP no re-contact"]["first_violation_time"] > t_disconnect
    assert v35["top compression while connected"]["time"] < t_disconnect
    assert w35["status"] == "ok", "a failed criterion is not a numerical failure"
    assert w35["criteria_summary"].startswith("criteria: ")

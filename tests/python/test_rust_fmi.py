"""Both FMUs in a second importer written in Rust, the `fmi` crate (rust-fmi, crates.io `fmi` 0.8.0;
issue 8, deliverable 6), against FMPy, bit for bit.

tests/rust-fmi/ (its own Cargo workspace, outside the main build; `cargo xtask test` builds it into
target/rust-fmi/debug/ where libclang is installed) runs each FMU alone for 10 s at 1 ms with the calls
and communication points of FMPy's `simulate_fmu`, saves the state on the way (fmi2GetFMUstate) and
replays the rest restored, deserialized and deserialized into a second instance. Here FMPy runs the
same experiment (read from the binary's summary.json) and every recorded value, the time included,
must have the same bits: both importers hand the same doubles to the same binary, so anything else
is a fault in one of them. The replays must equal FMPy's rows from the save time on, bit for bit.

tests/rust-fmi/examples/recoil.rs, the steps docs/interop.md gives for the `fmi` crate, is run
too and must print FMPy's numbers.

The last test holds the `fmi` crate's faults that docs/interop.md lists as observed; it fails when
a release fixes one, so that the page is corrected.

Skips with the reason when the binary is not built (no libclang), unless
RISER_COSIM_REQUIRE_RUST_FMI=1 (set by .ci/run), when that fails instead.
"""
import csv
import json
import os
import pathlib
import re
import subprocess

import numpy as np
import pytest

from conftest import FMU_DIR, ROOT, fmu_path

REQUIRED = os.environ.get("RISER_COSIM_REQUIRE_RUST_FMI") == "1"
BIN = pathlib.Path(os.environ.get("RUST_FMI_BIN", ROOT / "target" / "rust-fmi" / "debug" / "rust-fmi-check"))
FMUS = ["dat_tensioner", "riser_platform"]


@pytest.fixture(scope="module")
def rust_fmi(tmp_path_factory):
    if not BIN.exists():
        why = (f"{BIN} is not built: `cargo xtask test` builds tests/rust-fmi where libclang is installed "
               "(Debian: apt-get install libclang-dev)")
        if REQUIRED:
            pytest.fail(why + " but RISER_COSIM_REQUIRE_RUST_FMI=1")
        pytest.skip(why)
    for f in FMUS:
        fmu_path(f)
    out = tmp_path_factory.mktemp("rust-fmi")
    p = subprocess.run([str(BIN), str(FMU_DIR), str(out)], capture_output=True, text=True, timeout=600)
    summary_path = out / "summary.json"
    assert summary_path.exists(), f"rust-fmi-check wrote no summary (exit {p.returncode}):\n{p.stderr}"
    summary = json.loads(summary_path.read_text())
    return out, p, {e["fmu"]: e for e in summary["experiments"]}, summary


def read_csv(path):
    with open(path, newline="") as f:
        rows = list(csv.reader(f))
    head, body = rows[0], rows[1:]
    cols = {}
    for k, name in enumerate(head):
        text = [r[k] for r in body]
        # Integers (endstop.contacts) are written without a point; everything else as Rust's
        # shortest round-trip text, which float() reads back to the same bits.
        cols[name] = np.array([int(t) for t in text], dtype=np.int64) if all(t.lstrip("-").isdigit() for t in text) \
            else np.array([float(t) for t in text], dtype=np.float64)
    return cols


def fmpy_reference(ex):
    from fmpy import simulate_fmu
    r = simulate_fmu(fmu_path(ex["fmu"]), start_time=ex["start_time"], stop_time=ex["stop_time"],
                     step_size=ex["step_size"], output_interval=ex["step_size"],
                     start_values=ex["start_values"], output=ex["outputs"])
    return {name: np.asarray(r[name]) for name in ["time"] + ex["outputs"]}


def first_difference(name, ours, ref, times):
    """None when the two columns have the same bits, else where and by how much they differ."""
    if len(ours) != len(ref):
        return f"{name}: {len(ours)} rows against FMPy's {len(ref)}"
    if ref.dtype.kind == "f":
        a, b = np.asarray(ours, dtype=np.float64), ref.astype(np.float64)
        same = a.view(np.uint64) == b.view(np.uint64)
    else:
        a, b = np.asarray(ours, dtype=np.int64), ref.astype(np.int64)
        same = a == b
    if same.all():
        return None
    k = int(np.argmin(same))
    scale = max(float(np.max(np.abs(b))), 1e-300)
    return (f"{name}: {np.count_nonzero(~same)} of {len(b)} values differ, the first at t = {float(times[k])!r} "
            f"({a[k].item()!r} against FMPy's {b[k].item()!r}); largest difference {float(np.max(np.abs(a - b))) / scale:.1e} of its scale")


def test_rust_fmi_check_runs_and_replays_the_saved_state_bit_for_bit(rust_fmi):
    out, p, ex, summary = rust_fmi
    assert p.returncode == 0, f"rust-fmi-check exit {p.returncode}:\n{p.stderr}"
    assert summary["fmi_crate"] == "0.8.0"
    assert sorted(ex) == FMUS
    for fmu, e in ex.items():
        assert e["stop_time"] - e["start_time"] == 10.0 and e["step_size"] == 1e-3 and e["steps"] == 10_000
        assert e["start_time"] < e["save_time"] < e["stop_time"]
        assert e["serialized_state_bytes"] > 0
        assert e["replays"] == {"restored": "identical", "deserialized": "identical", "other-instance": "identical"}, fmu


@pytest.mark.parametrize("fmu", FMUS)
def test_fmi_crate_gives_fmpys_numbers_bit_for_bit(rust_fmi, fmu):
    out, p, ex, _ = rust_fmi
    e = ex[fmu]
    ref = fmpy_reference(e)
    # the experiments do something: the recoil reaches the cap-end stop, the platform heaves
    if fmu == "dat_tensioner":
        assert ref["piston.stroke"].min() <= 0 and ref["endstop.contacts"][-1] >= 1
    else:
        assert np.ptp(ref["platform.heave"]) > 0.05 and np.ptp(ref["wave.elevation"]) > 1.5
    ours = read_csv(out / f"{fmu}.csv")
    assert list(ours) == ["time"] + e["outputs"]
    faults = [d for d in (first_difference(c, ours[c], ref[c], ref["time"]) for c in ours) if d]
    assert not faults, "the fmi crate and FMPy differ:\n" + "\n".join(faults)
    # the replays from the saved state equal FMPy's uninterrupted run
    k = int(round((e["save_time"] - e["start_time"]) / e["step_size"]))
    assert ref["time"][k] == e["save_time"]
    for replay in ["restored", "deserialized", "other-instance"]:
        r = read_csv(out / f"{fmu}-{replay}.csv")
        faults = [d for d in (first_difference(c, r[c], ref[c][k:], ref["time"][k:]) for c in r) if d]
        assert not faults, f"{replay} against FMPy:\n" + "\n".join(faults)


@pytest.mark.parametrize("fmu", FMUS)
def test_fmi_crate_faults_are_as_docs_interop_says(rust_fmi, fmu):
    """The three faults of issue 8, observed on our FMUs; a fixed one fails here (update docs/interop.md)."""
    from fmpy import read_model_description
    out, p, ex, _ = rust_fmi
    f = ex[fmu]["faults"]

    # It drops unit, min, max and nominal: they are in the XML it accepted, not in what it parsed.
    d = f["dropped_attributes"]
    assert d["accepted"] and {"unit", "min", "max", "nominal"} <= set(d["xml"])
    assert set(d["parsed"]) == {"declaredType", "start", "derivative", "reinit"}

    # It rejects a model description over one standard attribute it does not know; FMPy (which
    # validates against the standard's XSD) reads the same file.
    u = f["unknown_standard_attribute"]
    assert not u["result"]["accepted"] and "canHandleMultipleSetPerTimeInstant" in u["result"]["error"]
    md = read_model_description(str(out / u["file"]), validate=True)
    assert any(v.canHandleMultipleSetPerTimeInstant is not None for v in md.modelVariables)

    # get_integer and get_boolean (safe functions) let the FMU write past the slice they are given.
    s = f["unchecked_slice_lengths"]
    for call in ["get_integer", "get_boolean"]:
        c = s[call]
        assert c["returned_ok"] and c["wrote_past_the_slice"] and c["value_past_the_slice"] == c["true_value"], call
    assert s["get_real"]["result"].startswith("panics")


def test_fmi_crate_steps_of_docs_interop_give_fmpys_recoil(rust_fmi):
    """The example docs/interop.md quotes (verbatim) prints FMPy's minimum stroke and velocity."""
    from fmpy import simulate_fmu
    example = ROOT / "tests" / "rust-fmi" / "examples" / "recoil.rs"
    assert example.read_text() in (ROOT / "docs" / "interop.md").read_text(), \
        "docs/interop.md does not quote tests/rust-fmi/examples/recoil.rs as it is"
    exe = BIN.parent / "examples" / "recoil"
    assert exe.exists(), f"{exe} is not built (cargo build --examples in tests/rust-fmi)"
    fmu = pathlib.Path(fmu_path("dat_tensioner"))
    # it opens target/fmu/dat_tensioner.fmu relative to where it runs
    assert fmu.parent.parts[-2:] == ("target", "fmu"), f"FMU_DIR {fmu.parent} does not end in target/fmu"
    p = subprocess.run([str(exe)], cwd=fmu.parent.parent.parent, capture_output=True, text=True, timeout=120)
    assert p.returncode == 0, p.stderr
    m = re.fullmatch(r"min stroke (\S+) m, min velocity (\S+) m/s\n", p.stdout)
    assert m, p.stdout
    r = simulate_fmu(str(fmu), start_time=0, stop_time=3, step_size=1e-3,
                     output_interval=1e-3, start_values={"rod.force": 288e3}, output=["piston.stroke", "piston.velocity"])
    # the minimum over the steps (FMPy's row 0 is the initialized state, before any step)
    assert float(m[1]) == r["piston.stroke"][1:].min() and float(m[2]) == r["piston.velocity"][1:].min(), p.stdout
    assert float(m[1]) < 0  # the piston reached its cap-end stop

"""FMPy cross-check of dat_tensioner.fmu (issue 2, item 6).

The tensioner FMU is validated by FMPy, simulated by FMPy in Co-Simulation, and compared with the same
model run in process by Rust (fmu-tensioner/examples/tensioner_run.rs) on the same input.
"""
import io
import subprocess

import numpy as np
from fmpy import simulate_fmu, read_model_description
from fmpy.validation import validate_fmu, validate_model_description

from conftest import fmu_path, example_bin

COLS = ["piston.stroke", "piston.velocity", "lpv.p", "hpv.p", "lpv.T", "hpv.T", "cylinder.force"]
H = 1e-3


def fmpy_run(force, stop):
    """FMPy drives the FMU with a constant rod force (None = the FMU's start value, the static force)."""
    start_values = {} if force is None else {"rod.force": force}
    return simulate_fmu(fmu_path("dat_tensioner"), fmi_type="CoSimulation", start_time=0.0, stop_time=stop,
                        step_size=H, output_interval=H, start_values=start_values, output=COLS + ["endstop.contacts"])


def rust_run(force, stop):
    out = subprocess.run([example_bin("tensioner_run"), "static" if force is None else repr(force), "0", repr(stop), repr(H)],
                         check=True, capture_output=True, text=True).stdout
    return np.genfromtxt(io.StringIO(out), delimiter=",", names=True, deletechars="")


def test_validates_without_problems():
    assert validate_fmu(fmu_path("dat_tensioner")) == []
    md = read_model_description(fmu_path("dat_tensioner"))
    assert validate_model_description(md, validate_variable_names=True, validate_model_structure=True) == []
    assert md.coSimulation.canGetAndSetFMUstate and md.coSimulation.canSerializeFMUstate


def test_static_force_holds_the_start_stroke():
    """At the static force (the FMU's start value for rod.force = cylinder.force_start) the piston must
    stay at y0 = 1.5 m within 1 mm for 10 s (issue 2)."""
    r = fmpy_run(None, 10.0)
    assert np.max(np.abs(r["piston.stroke"] - 1.5)) < 1e-3
    assert r["endstop.contacts"][-1] == 0


def test_recoil_to_cap_end():
    """Force dropped to the disconnected stack weight (288 kN): the piston retracts to the cap-end stop,
    the HPV-circuit pressure falls and the LPV-circuit pressure rises (docs/model.md §5.2-1)."""
    r = fmpy_run(288e3, 10.0)
    y = r["piston.stroke"]
    assert y.min() < 0.0 + 1e-3  # reaches the cap end (penetration into the stop is tiny and positive)
    assert abs(y[-1]) < 0.01  # comes to rest on it
    assert r["endstop.contacts"][-1] >= 1
    assert r["hpv.p"][-1] < r["hpv.p"][0]
    assert r["lpv.p"][-1] > r["lpv.p"][0]
    assert r["lpv.T"].max() > r["lpv.T"][0]


def test_fmpy_equals_in_process_rust_model():
    """Same input, same numbers: FMPy's run of the FMU equals the in-process Rust model to 1e-9
    relative (max over time of |a-b| / max|b| per variable)."""
    for force in (None, 288e3):
        a = fmpy_run(force, 5.0)
        b = rust_run(force, 5.0)
        assert len(a) == len(b)
        np.testing.assert_allclose(a["time"], b["time"], rtol=0, atol=1e-12)
        for c in COLS:
            scale = max(np.max(np.abs(b[c])), 1e-30)
            err = np.max(np.abs(a[c] - b[c])) / scale
            assert err < 1e-9, f"{c}: relative difference {err:.3e} (force={force})"

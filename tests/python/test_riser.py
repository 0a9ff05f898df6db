"""FMPy cross-check of riser_platform.fmu (issue 3, item 3).

Validated by FMPy, simulated by FMPy in Co-Simulation with zero payout (calm, and 2 m regular waves),
and compared with the same model run in process by Rust (fmu-riser/examples/riser_run.rs).
"""
import io
import subprocess

import numpy as np
from fmpy import simulate_fmu, read_model_description
from fmpy.validation import validate_fmu, validate_model_description

from conftest import fmu_path, example_bin

COLS = ["winch.tension", "platform.heave", "platform.surge", "lmrp.z", "riser.top_tension"]
H = 1e-3
T0, T1 = 0.0, 20.0  # before the disconnect at 28 s: the riser stays latched


def fmpy_run(wave_height, stop=T1):
    sv = {} if wave_height == 0 else {"waves.kind": 1, "waves.height": wave_height, "waves.period": 10.0}
    return simulate_fmu(fmu_path("riser_platform"), fmi_type="CoSimulation", start_time=T0, stop_time=stop,
                        step_size=H, output_interval=H, start_values=sv, output=COLS)


def rust_run(wave_height, stop=T1):
    out = subprocess.run([example_bin("riser_run"), repr(wave_height), repr(T0), repr(stop), repr(H)],
                         check=True, capture_output=True, text=True).stdout
    return np.genfromtxt(io.StringIO(out), delimiter=",", names=True, deletechars="")


def test_validates_without_problems():
    assert validate_fmu(fmu_path("riser_platform")) == []
    md = read_model_description(fmu_path("riser_platform"))
    assert validate_model_description(md, validate_variable_names=True, validate_model_structure=True) == []


def test_calm_zero_payout_stays_static():
    """Calm water, zero payout: the static state holds (heave and LMRP drift < 1 mm, wire tension
    constant within 0.1 %) -- issue 3."""
    r = fmpy_run(0.0)
    assert np.max(np.abs(r["platform.heave"])) < 1e-3
    assert np.max(np.abs(r["lmrp.z"] - r["lmrp.z"][0])) < 1e-3
    T = r["winch.tension"]
    assert np.max(np.abs(T - T[0])) / T[0] < 1e-3


def test_waves_zero_payout_tension_follows_heave():
    """2 m, 10 s waves, zero payout, riser latched: the wire is a fixed-length tether, so its tension
    oscillates at the wave period in phase with the platform heave (up when the platform rises).
    Fourier components at the wave frequency over [10, 27] s: the tension's amplitude is more than 1 %
    of its mean and its phase is within 60 degrees of the heave's (riser axial dynamics and pitch
    coupling shift it somewhat; opposite phase would mean a sign error)."""
    r = fmpy_run(2.0, stop=27.0)
    late = r["time"] > 10.0
    t, T, z = r["time"][late], r["winch.tension"][late], r["platform.heave"][late]
    e = np.exp(-2j * np.pi / 10.0 * t)
    cT, cz = 2 * np.mean((T - T.mean()) * e), 2 * np.mean((z - z.mean()) * e)
    assert abs(cT) > 0.01 * T.mean()
    assert abs(np.angle(cT / cz, deg=True)) < 60.0


def test_fmpy_equals_in_process_rust_model():
    """FMPy's run of the FMU equals the in-process Rust model to 1e-9 relative: max |a-b| over
    max(max |b|, 1) (the floor of 1 m or 1 N keeps quantities that are ~0 in calm water meaningful)."""
    for hw in (0.0, 2.0):
        a, b = fmpy_run(hw, stop=2.0), rust_run(hw, stop=2.0)
        assert len(a) == len(b)
        for c in COLS:
            scale = max(np.max(np.abs(b[c])), 1.0)
            err = np.max(np.abs(a[c] - b[c])) / scale
            assert err < 1e-9, f"{c}: relative difference {err:.3e} (H={hw})"

"""The win64 binaries of both FMUs, run under Wine, against the linux64 binaries run by FMPy (issue 15).

tests/wine/host.c, cross-compiled with MinGW-w64, LoadLibrary's `binaries/win64/<id>.dll` of each
FMU and drives it through the FMI 2.0 C API: instantiate (with the modelDescription's GUID, which
the binary computes from its own variable table, so a DLL from another revision is refused), set
up the experiment, set start values, initialize, DoStep. FMPy's FMU2Slave drives the linux64 `.so`
of the same FMU through the same calls in the same order, and the two trajectories are compared.

Tolerance. Both binaries are the same Rust source compiled without fast-math (no FMA contraction,
no reassociation), so +, -, *, / and sqrt round identically on both; what may differ is the C
math library (exp, ln, pow, sin, cos, ... from glibc on Linux, from msvcrt/MinGW-w64 on Windows),
each correct to about an ulp (1.1e-16 relative), and the rustc/LLVM release. The runs are damped
and stable, so such differences grow at most linearly with the steps: 10 000 steps times a few ulps
is about 1e-12 of each signal's scale. The tolerance is 1e-9 of the signal's largest magnitude over
the run, 1000x above that estimate (room for the conditioning of end-stop contacts and the wire
going slack) and still far below any real defect: one DoStep lost or doubled at the recoil's 3 m/s
moves the stroke by 3 mm (2e-3 of its 1.5 m scale), and a parameter read wrong changes the
trajectory at the percent level. The measured differences are written to target/wine/differences.json;
on 2026-12-14 none of the 13 compared signals was bit-identical, and the largest was 1.5e-11 of scale
(the riser's top tension, a stiff wire's EA times a small stretch, where the subtraction magnifies the
relative difference), the tensioner's stroke 1e-15 and its hpv.p 1e-15.

Skips with the reason when wine or MinGW-w64 is missing, or when the FMUs carry no win64 binary
(`cargo xtask fmu` found no Windows Rust toolchain), unless RISER_COSIM_REQUIRE_WIN64=1 (set by
.ci/run once it has installed the toolchain), when a missing binary fails instead.
"""
import json
import os
import pathlib
import shutil
import subprocess
import zipfile

import numpy as np
import pytest
from fmpy import read_model_description
from fmpy.fmi1 import FMICallException
from fmpy.fmi2 import FMU2Slave

from conftest import ROOT, fmu_path

WORK = ROOT / "target" / "wine"
RTOL = 1e-9
MINGW = "x86_64-w64-mingw32-gcc"
REQUIRED = os.environ.get("RISER_COSIM_REQUIRE_WIN64") == "1"

# The runs: start, step, number of steps, start values (name -> value), outputs compared.
RUNS = {
    # The README's recoil: the rod held at 288 kN (the hung-off stack's submerged weight) for 10 s.
    "dat_tensioner": dict(start=0.0, step=1e-3, steps=10_000, values={"rod.force": 288e3},
                          outputs=["piston.stroke", "piston.velocity", "hpv.p", "lpv.p", "hpv.T", "lpv.T",
                                   "cylinder.force", "endstop.force"]),
    # 2 m, 10 s regular waves from 0 s with the winch at zero payout; the LMRP is released at 8 s
    # and the stack drops onto the fixed wire: waves (sin, cos, exp), mooring, the riser's lumped
    # masses and the disconnect all run.
    "riser_platform": dict(start=0.0, step=1e-3, steps=10_000,
                           values={"waves.kind": 1, "waves.height": 2.0, "waves.period": 10.0, "disconnect.time": 8.0},
                           outputs=["winch.tension", "platform.heave", "platform.surge", "lmrp.z", "riser.top_tension"]),
}
NAN_INPUT = {"dat_tensioner": "rod.force", "riser_platform": "winch.payout_rate"}


def wine_program():
    for w in (shutil.which("wine64"), "/usr/lib/wine/wine64", shutil.which("wine")):
        if w and os.path.isfile(w) and os.access(w, os.X_OK):
            return w
    return None


def missing(what):
    pytest.skip(f"{what}; Debian: apt-get install wine64 gcc-mingw-w64-x86-64 rustc-web rust-web-src "
                f"(.ci/run does), then cargo xtask fmu")


def windows_path(p):
    """Wine maps drive Z: to the root of the Unix file system."""
    return "Z:" + str(pathlib.Path(p).resolve()).replace("/", "\\")


def wine_env():
    """A prefix of our own under target/wine, quiet, without Mono/Gecko installers or a display."""
    env = dict(os.environ, WINEPREFIX=str(WORK / "prefix"), WINEDEBUG="-all", WINEDLLOVERRIDES="mscoree=;mshtml=")
    env.pop("DISPLAY", None)
    return env


@pytest.fixture(scope="module")
def wine():
    """Build the host and the ProcessPrng shim, boot a Wine prefix under target/wine, return a runner."""
    program = wine_program()
    if program is None:
        missing("wine64 is not installed")
    if shutil.which(MINGW) is None:
        missing(f"{MINGW} (MinGW-w64) is not installed")
    WORK.mkdir(parents=True, exist_ok=True)
    bin_dir = WORK / "bin"
    bin_dir.mkdir(exist_ok=True)
    src = ROOT / "tests" / "wine"
    subprocess.run([MINGW, "-O2", "-Wall", "-o", bin_dir / "host.exe", src / "host.c"], check=True)
    # Beside host.exe, so the loader finds it before Wine's own bcryptprimitives (which lacks ProcessPrng).
    subprocess.run([MINGW, "-O2", "-Wall", "-shared", "-o", bin_dir / "bcryptprimitives.dll",
                    src / "prng_shim.c", "-ladvapi32"], check=True)
    env = wine_env()
    subprocess.run([program, "wineboot", "-i"], env=env, check=True, capture_output=True, timeout=300)

    def run(*args):
        r = subprocess.run([program, str(bin_dir / "host.exe"), *map(str, args)], env=env, capture_output=True,
                           text=True, timeout=600)
        out = r.stdout.replace("\r\n", "\n")
        assert r.returncode == 0, f"host.exe {args[0]} exited {r.returncode}:\n{out[-2000:]}\n{r.stderr[-2000:]}"
        return out
    return run


def unpack(name):
    """The FMU unpacked under target/wine/<id>; the win64 DLL's Windows path."""
    path = fmu_path(name)
    with zipfile.ZipFile(path) as z:
        if f"binaries/win64/{name}.dll" not in z.namelist():
            why = f"{path} carries no binaries/win64/{name}.dll (cargo xtask fmu found no Windows Rust toolchain)"
            if REQUIRED:
                pytest.fail(why + " but RISER_COSIM_REQUIRE_WIN64=1")
            missing(why)
        d = WORK / name
        shutil.rmtree(d, ignore_errors=True)
        z.extractall(d)
    return d, windows_path(d / "binaries" / "win64" / f"{name}.dll")


def variables(md):
    return {v.name: v for v in md.modelVariables}


def host_args(md, run):
    v = variables(md)
    sets = []
    for name, x in run["values"].items():
        kind = {"Real": "r", "Integer": "i", "Enumeration": "i", "Boolean": "b"}[v[name].type]
        sets.append(f"{kind}{v[name].valueReference}={x!r}" if kind == "r" else f"{kind}{v[name].valueReference}={int(x)}")
    return sets + ["--"] + [str(v[o].valueReference) for o in run["outputs"]]


EVERY = 10  # a row every 10 steps: 1001 rows per run, every step still taken on both sides


def linux_run(d, md, run):
    """The same calls as host.c, through FMPy on the linux64 binary."""
    v = variables(md)
    fmu = FMU2Slave(guid=md.guid, unzipDirectory=str(d), modelIdentifier=md.coSimulation.modelIdentifier,
                    instanceName="linux")
    fmu.instantiate(loggingOn=True)
    fmu.setupExperiment(startTime=run["start"])
    for name, x in run["values"].items():
        vr = [v[name].valueReference]
        if v[name].type == "Real":
            fmu.setReal(vr, [x])
        elif v[name].type == "Boolean":
            fmu.setBoolean(vr, [bool(x)])
        else:
            fmu.setInteger(vr, [int(x)])
    fmu.enterInitializationMode()
    fmu.exitInitializationMode()
    outs = [v[o].valueReference for o in run["outputs"]]
    rows = []
    for k in range(run["steps"] + 1):
        t = run["start"] + k * run["step"]
        if k % EVERY == 0 or k == run["steps"]:
            rows.append([t] + fmu.getReal(outs))
        if k == run["steps"]:
            break
        fmu.doStep(currentCommunicationPoint=t, communicationStepSize=run["step"])
    fmu.terminate()
    fmu.freeInstance()
    return np.array(rows)


def wine_run(wine, dll, md, run):
    out = wine("run", dll, md.guid, "", repr(run["start"]), repr(run["step"]), run["steps"], EVERY, *host_args(md, run))
    lines = out.splitlines()
    assert lines[-1] == "done", out[-2000:]
    rows = [l for l in lines if l and (l[0].isdigit() or l[0] == "-")]
    return np.array([[float(x) for x in l.split(",")] for l in rows])


def record(name, entry):
    f = WORK / "differences.json"
    data = json.loads(f.read_text()) if f.exists() else {}
    data[name] = entry
    f.write_text(json.dumps(data, indent=1) + "\n")


@pytest.mark.parametrize("name", list(RUNS))
def test_win64_binary_under_wine_matches_linux64(wine, name):
    d, dll = unpack(name)
    md = read_model_description(str(d / "modelDescription.xml"))
    run = RUNS[name]
    win = wine_run(wine, dll, md, run)
    lin = linux_run(d, md, run)
    assert win.shape == lin.shape, (win.shape, lin.shape)
    assert np.array_equal(win[:, 0], lin[:, 0])
    assert np.all(np.isfinite(win))
    entry = {}
    for j, col in enumerate(run["outputs"], start=1):
        scale = np.max(np.abs(lin[:, j]))
        diff = np.max(np.abs(win[:, j] - lin[:, j]))
        entry[col] = {"max_abs_diff": float(diff), "scale": float(scale),
                      "relative": float(diff / scale) if scale > 0 else 0.0,
                      "bit_identical": bool(np.array_equal(win[:, j], lin[:, j]))}
    record(name, entry)
    for col, e in entry.items():
        assert e["max_abs_diff"] <= RTOL * e["scale"], f"{name} {col}: win64 differs from linux64 by {e}"
    # The run did what it was set up to do, on Windows too (so that agreement is not agreement on nothing).
    if name == "dat_tensioner":
        stroke = win[:, 1]
        assert stroke[0] > 1.0 and abs(stroke[-1]) < 1e-2, "the piston recoils from the start stroke onto the cap end"
    else:
        tension = win[:, run["outputs"].index("winch.tension") + 1]
        heave = win[:, run["outputs"].index("platform.heave") + 1]
        assert np.ptp(heave) > 0.5, "the platform heaves in the 2 m waves"
        assert np.ptp(tension[win[:, 0] > 0]) > 0.05 * np.max(tension), "the wire tension changes after the release"


@pytest.mark.parametrize("name", list(RUNS))
def test_nan_input_is_an_error_through_the_hosts_logger_under_wine(wine, name):
    d, dll = unpack(name)
    md = read_model_description(str(d / "modelDescription.xml"))
    var = NAN_INPUT[name]
    out = wine("nan", dll, md.guid, "", variables(md)[var].valueReference)
    assert "status 3" in out.splitlines(), out  # fmi2Error
    errors = [l for l in out.splitlines() if l.startswith("log 3 ")]
    assert errors and any(f"'{var}'" in l for l in errors), f"no fmi2Error message naming {var} reached the logger:\n{out}"


# Steps before the state is saved and after it: the tensioner saved mid-recoil (0.3 s) and run through
# the cap-end hit (0.512 s); the riser saved at the release (0 s) and run 2 s on.
STATE_STEPS = {"dat_tensioner": (300, 2000), "riser_platform": (8000, 2000)}
# Whose serialized state one platform's binary restores from the other's. The riser's restore check
# (fmu-riser/src/system.rs, check_restored) requires everything derived from the parameters (the hull,
# the line, the mooring layout) to be bit for bit what this binary computes from them, and the hull's
# quantities come out different in the last bit (glibc vs msvcrt, rustc 1.95 vs 1.96): the linux64 binary refuses a win64
# state. FMI 2.0 does not ask for states portable between platforms; what the test requires there is
# a clean refusal.
STATE_PORTABLE = {"dat_tensioner"}


def linux_reference(d, md, run, n1, n2):
    """linux64 through FMPy: the outputs after n1 and n1 + n2 steps, each output's largest magnitude on
    the way, and a function that continues the linux64 FMU from a serialized state for n2 steps."""
    v = variables(md)
    outs = [v[o].valueReference for o in run["outputs"]]

    def fresh(name):
        fmu = FMU2Slave(guid=md.guid, unzipDirectory=str(d), modelIdentifier=md.coSimulation.modelIdentifier,
                        instanceName=name)
        fmu.instantiate()
        fmu.setupExperiment(startTime=run["start"])
        for var, x in run["values"].items():
            vr = [v[var].valueReference]
            {"Real": lambda: fmu.setReal(vr, [x]), "Boolean": lambda: fmu.setBoolean(vr, [bool(x)])}.get(
                v[var].type, lambda: fmu.setInteger(vr, [int(x)]))()
        fmu.enterInitializationMode()
        fmu.exitInitializationMode()
        return fmu

    def steps(fmu, first, n):
        for k in range(first, first + n):
            fmu.doStep(currentCommunicationPoint=run["start"] + k * run["step"], communicationStepSize=run["step"])

    fmu = fresh("reference")
    scale = np.abs(np.array(fmu.getReal(outs)))
    at = {}
    for k in range(n1 + n2):
        steps(fmu, k, 1)
        y = np.array(fmu.getReal(outs))
        scale = np.maximum(scale, np.abs(y))
        if k + 1 in (n1, n1 + n2):
            at[k + 1] = y
    fmu.terminate()
    fmu.freeInstance()

    def continue_from(serialized):
        f = fresh("restored")
        state = f.deSerializeFMUstate(serialized)
        f.setFMUstate(state)
        steps(f, n1, n2)
        y = np.array(f.getReal(outs))
        f.freeFMUstate(state)
        f.terminate()
        f.freeInstance()
        return y
    return at[n1], at[n1 + n2], scale, continue_from


@pytest.mark.parametrize("name", list(RUNS))
def test_two_instances_and_fmu_state_under_wine(wine, name):
    """On the second ABI: two instances in one process do not share state; fmi2GetFMUstate/SetFMUstate
    replays a stretch bit for bit; the serialized state restores into another instance bit for bit,
    and the tensioner's into the linux64 binary too (the byte format is the same on both), which then
    goes on like win64 (STATE_PORTABLE: the riser's is refused there)."""
    d, dll = unpack(name)
    md = read_model_description(str(d / "modelDescription.xml"))
    run = RUNS[name]
    n1, n2 = STATE_STEPS[name]
    out = wine("state", dll, md.guid, "", repr(run["start"]), repr(run["step"]), n1, n2, *host_args(md, run))
    assert out.splitlines()[-1] == "done", out[-2000:]
    rows = dict(l.split(" ", 1) for l in out.splitlines() if " " in l and not l.startswith("log "))
    values = {k: np.array([float(x) for x in rows[k].split(",")]) for k in ("twin_a", "twin_b", "after", "replay", "restored")}
    # the same binary, the same calls: identical, not merely close
    assert rows["twin_a"] == rows["twin_b"], "two instances stepped alternately came apart"
    assert rows["replay"] == rows["after"], "fmi2SetFMUstate did not bring the instance back to the saved state"
    assert rows["restored"] == rows["after"], "the deserialized state did not continue like the original"
    at_n1, at_end, scale, continue_from = linux_reference(d, md, run, n1, n2)
    tol = RTOL * scale
    assert np.all(np.abs(values["twin_a"][1:] - at_n1) <= tol), (values["twin_a"], at_n1)
    assert np.all(np.abs(values["after"][1:] - at_end) <= tol), (values["after"], at_end)
    assert not np.allclose(at_n1, at_end), "the stretch after the saved state changes the outputs"
    serialized = bytes.fromhex(rows["state"])
    if name in STATE_PORTABLE:
        linux_from_win = continue_from(serialized)
        assert np.all(np.abs(linux_from_win - values["after"][1:]) <= tol), (linux_from_win, values["after"])
    else:
        # Refused, not taken in half: fmi2Error from fmi2DeSerializeFMUstate.
        with pytest.raises(FMICallException, match="fmi2DeSerializeFMUstate failed with status 3"):
            continue_from(serialized)


# cosim.exe (cargo xtask windows, or cargo xtask test where the toolchain is installed) under Wine with the
# win64 binaries of the scenario archive's FMUs, against target/release/cosim with their linux64 ones.
# 88 000 coupled steps with end-stop hits and the wire going slack (waves-2m: four cap-end impacts), so
# the bound is wider than for the FMUs alone: a few ulps per step grow to about 1e-11 of scale over the
# steps, and each impact's timing magnifies that. 1e-7 of each column's largest magnitude, plus 1e-12 in
# the column's SI unit for the columns that are zero but for rounding (the calm case's pitch, ~1e-11
# rad); one 1 ms step shifted anywhere in the exchange moves the stroke by millimetres (1e-3).
COSIM_RTOL, COSIM_ATOL = 1e-7, 1e-12
COSIM_EXE = ROOT / "target" / "win64" / "x86_64-pc-windows-gnu" / "release" / "cosim.exe"


def read_results(path):
    import csv
    with open(path) as f:
        rows = list(csv.reader(f))
    as_number = lambda x: 1.0 if x == "true" else 0.0 if x == "false" else float(x)
    return rows[0], np.array([[as_number(x) for x in r] for r in rows[1:]])


@pytest.mark.parametrize("scenario", ["calm-disconnect", "waves-2m"])
def test_cosim_exe_under_wine_matches_linux64(wine, scenario):
    if not COSIM_EXE.exists():
        why = f"{COSIM_EXE} does not exist (cargo xtask windows builds it)"
        if REQUIRED:
            pytest.fail(why + " but RISER_COSIM_REQUIRE_WIN64=1")
        missing(why)
    ssp = ROOT / "target" / "ssp" / f"{scenario}.ssp"
    with zipfile.ZipFile(ssp) as z:
        fmus = [n for n in z.namelist() if n.endswith(".fmu")]
        assert fmus, f"{ssp} holds no FMU"
        for n in fmus:
            with zipfile.ZipFile(z.open(n)) as inner:
                assert any(e.startswith("binaries/win64/") for e in inner.namelist()), f"{ssp}: {n} has no win64 binary"
    out_win, out_lin = WORK / "cosim" / f"{scenario}-win64", WORK / "cosim" / f"{scenario}-linux64"
    for d in (out_win, out_lin):
        shutil.rmtree(d, ignore_errors=True)
    # cosim.exe needs ProcessPrng too: a copy runs beside the shim (and the FMUs' DLLs, loaded into its
    # process, get the same one), so that nothing is added to the build's own folder
    exe = WORK / "bin" / "cosim.exe"
    shutil.copy(COSIM_EXE, exe)
    r = subprocess.run([wine_program(), str(exe), "run", windows_path(ssp), "--output", windows_path(out_win), "--quiet"],
                       env=wine_env(),
                       capture_output=True, text=True, timeout=600)
    assert r.returncode == 0, r.stderr[-3000:]
    cosim = os.environ.get("COSIM_BIN", str(ROOT / "target" / "release" / "cosim"))
    subprocess.run([cosim, "run", str(ssp), "--output", str(out_lin), "--quiet"], check=True, capture_output=True, timeout=600)
    hw, w = read_results(out_win / "results.csv")
    hl, lin = read_results(out_lin / "results.csv")
    assert hw == hl and w.shape == lin.shape
    assert np.array_equal(w[:, 0], lin[:, 0])
    scale = np.max(np.abs(lin), axis=0)
    diff = np.max(np.abs(w - lin), axis=0)
    rel = diff / np.where(scale > 0, scale, 1)
    real = scale > 1e-6  # leaves out the columns that are zero but for rounding (their relative difference is noise)
    record(f"cosim {scenario}", {
        "largest_relative": {hl[j]: float(rel[j]) for j in np.argsort(-np.where(real, rel, -1))[:5]},
        "largest_relative_of_rounding_level_columns": {hl[j]: [float(diff[j]), float(scale[j])] for j in np.where(~real)[0]},
        "bit_identical_columns": int(np.sum(diff == 0)), "columns": len(hl)})
    bad = [f"{hl[j]}: {diff[j]:.3g} of {scale[j]:.3g}" for j in range(len(hl)) if diff[j] > COSIM_RTOL * scale[j] + COSIM_ATOL]
    assert not bad, f"{scenario}: cosim.exe under Wine differs from linux64 in " + "; ".join(bad)
    jw, jl = (json.loads((d / "run.json").read_text()) for d in (out_win, out_lin))
    assert jw["status"] == jl["status"] == "ok"
    assert [(c["name"], c["pass"]) for c in jw["criteria"]] == [(c["name"], c["pass"]) for c in jl["criteria"]]

"""The other co-simulation tools ("peers") driven on the shipped FMUs and scenario archives, and the
comparison with `cosim run --scheme jacobi` (issue 8; docs/interop.md). Shared by the pytests
(tests/python/test_interop.py) and `cargo xtask interop` (tools/interop/interop.py).

A peer that is not installed raises `Missing` with the reason and what to install; the pytests turn it
into a skip, the xtask into a "skipped" line. Each peer's runner returns {column: array} with one row
per communication point after the first step (the values after the step that ends at row['time']).

The measure: for each of REAL, the largest |peer - cosim| over all communication points divided by the
largest |cosim| of that column over the span (a pointwise relative error means nothing where the stroke
crosses zero); the end-stop contact counts (COUNTS) equal at the end. Goal TOL and equal counts.
"""
import csv
import ctypes
import glob
import os
import pathlib
import shutil
import subprocess
import sys
import tempfile
import zipfile

import numpy as np
from lxml import etree

STEP = 1e-3
REAL = ["tensioner.piston.stroke", "tensioner.hpv.p", "riser.winch.tension"]
COUNTS = ["tensioner.endstop.contacts", "riser.endstop.contacts"]
TOL = 1e-6
SCENARIOS = ["calm-disconnect", "calm-disconnect-arv", "calm-disconnect-mud", "waves-2m", "waves-2m-current", "waves-3.5m"]

NS_SSD = "{http://ssp-standard.org/SSP1/SystemStructureDescription}"


class Missing(Exception):
    """The peer is not installed (or its library does not load); the message says what to do."""


# --- the archives -------------------------------------------------------------------------------------------

def _ssd_root(path):
    with zipfile.ZipFile(path) as z:
        return etree.fromstring(z.read("SystemStructure.ssd"))


def default_experiment(path):
    """(startTime, stopTime) of the archive's ssd:DefaultExperiment (FMPy's reader leaves it out)."""
    from riser_cosim.fmpy_ssp import experiment
    return experiment(path)[:2]


def model_name(path):
    """The archive's model name (the name of ssd:SystemStructureDescription)."""
    return _ssd_root(path).get("name")


def osp_step(path):
    """baseStepSize of the OSP annotation of the DefaultExperiment (None without one)."""
    e = _ssd_root(path).find(".//{http://opensimulationplatform.com/SSP/OSPAnnotations}FixedStepAlgorithm")
    return None if e is None else float(e.get("baseStepSize"))


def oms_step(path):
    """stepSize of OMSimulator's fixed-step master in the system's first annotation (None without one)."""
    e = _ssd_root(path).find(".//{https://raw.githubusercontent.com/OpenModelica/OMSimulator/master/schema/oms.xsd}FixedStepMaster")
    return None if e is None else float(e.get("stepSize"))


def cosim_step(path):
    """The step of the cosim master annotation."""
    return float(_ssd_root(path).find(".//{urn:org.riser-cosim:master}Master").get("step"))


# --- cosim, and the measure ---------------------------------------------------------------------------------

def cosim_reference(cosim, path, start, out):
    """{column: array} of `cosim run --scheme jacobi` from `start` to the scenario's stop time, one row
    per step, the first at `start` (the initialized state)."""
    subprocess.run([str(cosim), "run", str(path), "--scheme", "jacobi", "--step", str(STEP), "--start", f"{start:g}",
                    "--vars", ",".join(REAL + COUNTS), "--output", str(out), "--quiet"], check=True, capture_output=True)
    with open(pathlib.Path(out) / "results.csv") as f:
        rows = list(csv.reader(f))
    return {h: np.array([float(r[i]) for r in rows[1:]]) for i, h in enumerate(rows[0])}


def compare(ref, start, peer):
    """Largest difference of the peer's rows against cosim's row at the same time, relative to cosim's
    largest magnitude of the column over the span, with the time where it is largest; and the final
    contact counts of both ({column: (peer, cosim)})."""
    k = np.rint((peer["time"] - start) / STEP).astype(int)
    assert np.all(np.abs(ref["time"][k] - peer["time"]) < 1e-9), "the peer's times are not on cosim's 1 ms grid"
    diff = {}
    for c in REAL:
        scale = np.max(np.abs(ref[c][k]))
        d = np.abs(peer[c] - ref[c][k])
        i = int(np.argmax(d))
        diff[c] = (d[i] / scale, float(peer["time"][i]))
    counts = {c: (int(peer[c][-1]), int(ref[c][k[-1]])) for c in COUNTS}
    return diff, counts


def verdict(diff, counts):
    return "; ".join([f"{c} {r:.2e} at t = {t:.3f} s" for c, (r, t) in diff.items()]
                     + [f"{c} {a} (cosim {b})" for c, (a, b) in counts.items()])


def matches(diff, counts):
    return all(r <= TOL for r, _ in diff.values()) and all(a == b for a, b in counts.values())


def largest(diff):
    """(relative difference, column, time) of the column that differs most."""
    c = max(diff, key=lambda c: diff[c][0])
    return diff[c][0], c, diff[c][1]


# --- libcosim (Open Simulation Platform) --------------------------------------------------------------------

def libcosim():
    try:
        from libcosimpy.CosimExecution import CosimExecution  # noqa: F401
        from libcosimpy.CosimLogging import log_output_level, CosimLogLevel
    except ImportError as e:
        raise Missing(f"libcosimpy (libcosim) is not installed ({e}): pip install -r tests/python/requirements.txt")
    log_output_level(CosimLogLevel.WARNING)


def run_libcosim(path, stop):
    """The archive as shipped: from_ssp_file(path) without a step size (the OSP annotation gives it;
    without one, libcosimpy 0.0.6 ends the process with a segmentation fault). Returns (rows, start)."""
    libcosim()
    from libcosimpy.CosimExecution import CosimExecution
    from libcosimpy.CosimObserver import CosimObserver
    ex = CosimExecution.from_ssp_file(str(path))
    obs = CosimObserver.create_last_value()
    ex.add_observer(obs)
    idx, vr = {}, {}
    for inst in ("riser", "tensioner"):
        idx[inst] = ex.slave_index_from_instance_name(inst)
        for v in ex.slave_variables(idx[inst]):
            vr[f"{inst}.{v.name.decode()}"] = v.reference
    rows = {c: [] for c in ["time"] + REAL + COUNTS}
    t = ex.status().current_time  # ns, from the DefaultExperiment of the file
    for _ in range(int(round((stop - t * 1e-9) / STEP))):
        assert ex.step(1), "libcosim failed a step"
        rows["time"].append(ex.status().current_time * 1e-9)
        for c in REAL:
            rows[c].append(obs.last_real_values(idx[c.split(".")[0]], [vr[c]])[0])
        for c in COUNTS:
            rows[c].append(obs.last_integer_values(idx[c.split(".")[0]], [vr[c]])[0])
    return {c: np.array(v, dtype=float) for c, v in rows.items()}, t * 1e-9


# --- ecos (ecospy) ------------------------------------------------------------------------------------------

def ecos():
    try:
        from ecospy.EcosSimulation import EcosSimulation
        from ecospy.lib import EcosLib
    except ImportError as e:
        raise Missing(f"ecospy is not installed ({e}): pip install -r tests/python/requirements.txt")
    except OSError as e:  # the wheel's library needs Debian's libtbb12
        raise Missing(f"ecospy's library does not load ({e}): apt-get install libtbb12")
    EcosLib.set_log_level("warn")
    return EcosSimulation, EcosLib


def run_ecos(path, name, start, stop):
    """(rows, None), or (None, ecos's message) when it refuses to start."""
    EcosSimulation, EcosLib = ecos()
    before = set(glob.glob(os.path.join(tempfile.gettempdir(), "ecos_ssp_*")))
    sim = EcosSimulation(ssp_path=str(path), step_size=STEP)
    try:
        # ecos applies the one parameter set named here to every component that has one of that
        # name: the shipped files name each component's set after the scenario.
        if not sim.init(start, name):
            return None, EcosLib.get_last_error()
        rows = {c: [] for c in ["time"] + REAL + COUNTS}
        for _ in range(int(round((stop - start) / STEP))):
            rows["time"].append(sim.step(1))
            for c in REAL:
                rows[c].append(sim.get_real(c.replace(".", "::", 1)))
            for c in COUNTS:
                rows[c].append(sim.get_integer(c.replace(".", "::", 1)))
        return {c: np.array(v, dtype=float) for c, v in rows.items()}, None
    finally:
        sim.free()
        # ecos's own fault: it unpacks the archive into /tmp/ecos_ssp_<uuid> and leaves it there
        for d in set(glob.glob(os.path.join(tempfile.gettempdir(), "ecos_ssp_*"))) - before:
            shutil.rmtree(d, ignore_errors=True)


# --- FMPy's SSP simulator -----------------------------------------------------------------------------------

def fmpy():
    try:
        import fmpy as f
    except ImportError as e:
        raise Missing(f"FMPy is not installed ({e}): pip install -r tests/python/requirements.txt")
    return f


def run_fmpy_ssp(path, start, stop, exchange=False):
    """FMPy's simulate_ssp through riser_cosim.fmpy_ssp (python/riser_cosim), which passes the
    components' parameter sets (FMPy ignores them) and labels each row with the end of its step;
    `exchange` adds the initial exchange FMPy's loop leaves out (False: FMPy's own start-up)."""
    fmpy()
    from riser_cosim.fmpy_ssp import simulate_ssp
    r = simulate_ssp(path, start_time=start, stop_time=stop, step_size=STEP, exchange=exchange)
    return {c: np.asarray(r[c], dtype=float) for c in ["time"] + REAL + COUNTS}


# --- OMSimulator --------------------------------------------------------------------------------------------

OMS_HINT = ("build it from its public sources (docs/interop.md, 'Building OMSimulator') and set "
            "OMSIMULATOR_PYTHON_PATH to the folder that holds its Python package OMSimulator/ "
            "(<prefix>/lib/x86_64-linux-gnu), or OMSIMULATOR_HOME to the install prefix")


def omsimulator_path():
    """Where OMSimulator's Python package is looked for, before the default sys.path."""
    if os.environ.get("OMSIMULATOR_PYTHON_PATH"):
        return os.environ["OMSIMULATOR_PYTHON_PATH"]
    if os.environ.get("OMSIMULATOR_HOME"):
        return os.path.join(os.environ["OMSIMULATOR_HOME"], "lib", "x86_64-linux-gnu")
    return None


class Oms:
    """OMSimulator's C API (libOMSimulator.so, loaded by its Python package) with its messages
    collected: `messages` holds (level, text) of every message since the last `clear()`."""

    LEVELS = {0: "info", 1: "warning", 2: "error", 3: "debug", 4: "trace"}

    def __init__(self):
        where = omsimulator_path()
        if where and where not in sys.path:
            sys.path.insert(0, where)
        try:
            from OMSimulator import Capi
        except ImportError as e:
            raise Missing(f"OMSimulator is not importable ({e}): {OMS_HINT}")
        except OSError as e:
            raise Missing(f"OMSimulator's library does not load ({e})")
        self.capi = Capi
        self.lib = Capi.obj
        self.version = Capi.getVersion()
        self.messages = []
        callback_type = ctypes.CFUNCTYPE(None, ctypes.c_int, ctypes.c_char_p)
        self._callback = callback_type(lambda level, text: self.messages.append((self.LEVELS.get(level, str(level)), text.decode(errors="replace"))))
        self.lib.oms_setLoggingCallback.argtypes = [callback_type]
        self.lib.oms_setLoggingCallback(self._callback)
        self.lib.oms_importFile.argtypes = [ctypes.c_char_p, ctypes.POINTER(ctypes.c_char_p)]
        for f in ("oms_getStartTime", "oms_getStopTime", "oms_getFixedStepSize", "oms_getTime"):
            getattr(self.lib, f).argtypes = [ctypes.c_char_p, ctypes.POINTER(ctypes.c_double)]
        self.lib.oms_doStep.argtypes = [ctypes.c_char_p]

    def clear(self):
        self.messages = []

    def errors(self):
        return [m for level, m in self.messages if level == "error"]

    def check(self, status, what):
        status = getattr(status, "value", status)  # the Capi wrappers return an Enum, the C calls an int
        if status != 0:
            raise RuntimeError(f"OMSimulator: {what} returned status {status}: {'; '.join(self.errors()) or 'no message'}")

    def get(self, getter, cref):
        v = ctypes.c_double()
        self.check(getattr(self.lib, getter)(cref.encode(), ctypes.byref(v)), f"{getter}({cref})")
        return v.value

    def get_real(self, cref):
        v, status = self.capi.getReal(cref)
        self.check(status, f"getReal({cref})")
        return v

    def get_integer(self, cref):
        v, status = self.capi.getInteger(cref)
        self.check(status, f"getInteger({cref})")
        return v


_oms = []


def omsimulator():
    """The one OMSimulator of this process (its scope and logging callback are process-wide)."""
    if not _oms:
        _oms.append(Oms())
    return _oms[0]


def run_omsimulator(path, work):
    """The archive as shipped, through oms_importFile: the model, its master (the system's
    org.openmodelica annotation), start and stop (ssd:DefaultExperiment) and step all from the file;
    one master step at a time. Returns (rows, details) with details = {model, start, stop, step,
    warnings}: OMSimulator's own warnings, e.g. a schema it could not load (then it does not validate
    the file). Raises RuntimeError with OMSimulator's errors when it refuses the file."""
    oms = omsimulator()
    work = pathlib.Path(work)
    work.mkdir(parents=True, exist_ok=True)
    oms.clear()
    oms.check(oms.capi.setTempDirectory(str(work)), "setTempDirectory")
    cref = ctypes.c_char_p()
    oms.check(oms.lib.oms_importFile(str(path).encode(), ctypes.byref(cref)), f"importFile({path})")
    model = cref.value.decode()
    try:
        system = f"{model}.riser_tensioner"
        details = {"model": model, "start": oms.get("oms_getStartTime", model), "stop": oms.get("oms_getStopTime", model),
                   "step": oms.get("oms_getFixedStepSize", system)}
        oms.check(oms.capi.setResultFile(model, "", 0), "setResultFile")  # no result file: the values are read below
        oms.check(oms.capi.instantiate(model), "instantiate")
        oms.check(oms.capi.initialize(model), "initialize")
        rows = {c: [] for c in ["time"] + REAL + COUNTS}
        start, stop = details["start"], details["stop"]
        for _ in range(int(round((stop - start) / details["step"]))):
            oms.check(oms.lib.oms_doStep(model.encode()), "doStep")
            rows["time"].append(oms.get("oms_getTime", model))
            for c in REAL:
                rows[c].append(oms.get_real(f"{system}.{c}"))
            for c in COUNTS:
                rows[c].append(oms.get_integer(f"{system}.{c}"))
        oms.check(oms.capi.terminate(model), "terminate")
        details["warnings"] = [m for level, m in oms.messages if level == "warning"]
        details["errors"] = oms.errors()
        out = {c: np.array(v, dtype=float) for c, v in rows.items()}
        # OMSimulator adds the step up for its clock (like ecos and FMPy): put its rows on the grid,
        # after checking they are within round-off of it
        grid = start + np.rint((out["time"] - start) / STEP) * STEP
        assert np.max(np.abs(grid - out["time"])) < 1e-6, "OMSimulator's times are off the 1 ms grid"
        details["clock_drift"] = float(np.max(np.abs(grid - out["time"])))
        out["time"] = grid
        return out, details
    finally:
        oms.capi.delete(model)


# --- each FMU alone (the steps of docs/interop.md) ----------------------------------------------------------

# (FMU, instance, start values, outputs compared, seconds): the README's recoil (the rod held at 288 kN,
# the hung-off stack, below the 374 kN set point: the piston reaches its cap-end stop), and the riser
# with the payout held at 0 in 2 m regular waves (full height from t = 0: the ramp is put at [-8, 0] s)
ALONE = {
    "dat_tensioner": ("tensioner", {"rod.force": 288e3}, ["piston.stroke", "piston.velocity", "hpv.p"], 3.0),
    "riser_platform": ("riser", {"waves.kind": 1, "waves.ramp_start": -8.0}, ["winch.tension", "platform.heave", "riser.top_tension"], 3.0),
}
ALONE_TOL = 1e-9


def alone_fmpy(fmu, fmu_path):
    fmpy()
    from fmpy import simulate_fmu
    inst, start_values, outputs, stop = ALONE[fmu]
    r = simulate_fmu(str(fmu_path), start_time=0, stop_time=stop, step_size=STEP, output_interval=STEP,
                     start_values=start_values, output=outputs)
    return {c: r[c][1:] for c in outputs}  # after each step (row 0 is the initialized state)


def alone_difference(fmu, ref, peer):
    """(largest relative difference, column) of the peer's outputs against FMPy's, each relative to
    its largest magnitude; checks first that the experiment does what it is for."""
    if fmu == "dat_tensioner":
        assert min(ref["piston.stroke"]) <= 0, "the recoil does not reach the cap-end stop in 3 s"
    else:
        assert np.ptp(ref["platform.heave"]) > 0.01, "the platform does not heave in the waves (calm: < 1 mm)"
    worst = (0.0, None)
    for c, v in ref.items():
        assert len(peer[c]) == len(v), f"{c}: {len(peer[c])} rows, FMPy {len(v)}"
        d = float(np.max(np.abs(np.asarray(peer[c]) - v)) / np.max(np.abs(v)))
        worst = max(worst, (d, c), key=lambda x: x[0])
    return worst


def alone_libcosim(fmu, fmu_path):
    libcosim()
    from libcosimpy.CosimExecution import CosimExecution
    from libcosimpy.CosimSlave import CosimLocalSlave
    from libcosimpy.CosimObserver import CosimObserver
    inst, start_values, outputs, stop = ALONE[fmu]
    ex = CosimExecution.from_step_size(step_size=int(round(STEP * 1e9)))  # ns
    i = ex.add_local_slave(CosimLocalSlave(fmu_path=str(fmu_path), instance_name=inst))
    vr = {v.name.decode(): v.reference for v in ex.slave_variables(i)}
    for name, value in start_values.items():
        if isinstance(value, int):
            ex.integer_initial_value(i, vr[name], value)
        else:
            ex.real_initial_value(i, vr[name], value)
    obs = CosimObserver.create_last_value()
    ex.add_observer(obs)
    peer = {c: [] for c in outputs}
    for _ in range(int(round(stop / STEP))):
        assert ex.step(1)
        for c in outputs:
            peer[c].append(obs.last_real_values(i, [vr[c]])[0])
    return peer


def alone_ecos(fmu, fmu_path):
    EcosSimulation, EcosLib = ecos()
    from ecospy.EcosSimulationStructure import EcosSimulationStructure
    inst, start_values, outputs, stop = ALONE[fmu]
    with EcosSimulationStructure() as ss:
        ss.add_model(inst, str(fmu_path))
        ss.add_parameter_set("start", {f"{inst}::{k}": v for k, v in start_values.items()})
        sim = EcosSimulation(structure=ss, step_size=STEP)
    try:
        assert sim.init(0, "start"), EcosLib.get_last_error()
        peer = {c: [] for c in outputs}
        for _ in range(int(round(stop / STEP))):
            sim.step(1)
            for c in outputs:
                peer[c].append(sim.get_real(f"{inst}::{c}"))
    finally:
        sim.free()
    return peer


def alone_omsimulator(fmu, fmu_path, work):
    """The FMU in a weakly coupled system of its own (Capi: newModel, addSystem, addSubModel), the
    start values set between instantiate and initialize, one master step of 1 ms at a time."""
    oms = omsimulator()
    inst, start_values, outputs, stop = ALONE[fmu]
    work = pathlib.Path(work)
    work.mkdir(parents=True, exist_ok=True)
    oms.clear()
    oms.check(oms.capi.setTempDirectory(str(work)), "setTempDirectory")
    model = f"alone_{inst}"
    oms.check(oms.capi.newModel(model), "newModel")
    try:
        root = f"{model}.root"
        oms.check(oms.capi.addSystem(root, 1), "addSystem")  # 1: oms_system_wc, weakly coupled
        oms.check(oms.capi.addSubModel(f"{root}.{inst}", str(fmu_path)), "addSubModel")
        oms.check(oms.capi.setStartTime(model, 0.0), "setStartTime")
        oms.check(oms.capi.setStopTime(model, stop), "setStopTime")
        oms.check(oms.capi.setFixedStepSize(root, STEP), "setFixedStepSize")
        oms.check(oms.capi.setResultFile(model, "", 0), "setResultFile")
        oms.check(oms.capi.instantiate(model), "instantiate")
        for name, value in start_values.items():
            setter = oms.capi.setInteger if isinstance(value, int) else oms.capi.setReal
            oms.check(setter(f"{root}.{inst}.{name}", value), f"set {name}")
        oms.check(oms.capi.initialize(model), "initialize")
        peer = {c: [] for c in outputs}
        for _ in range(int(round(stop / STEP))):
            oms.check(oms.lib.oms_doStep(model.encode()), "doStep")
            for c in outputs:
                peer[c].append(oms.get_real(f"{root}.{inst}.{c}"))
        oms.check(oms.capi.terminate(model), "terminate")
        return peer
    finally:
        oms.capi.delete(model)

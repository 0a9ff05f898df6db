"""A minimal Python co-simulation master over FMPy's low-level FMU2Slave, running riser_platform and
dat_tensioner with the paper's Gauss-Seidel scheme (riser first, the tensioner one exchange behind).

It is the independent reference for `cosim` (tests/python/test_parity.py compares the two to 1e-9) and
the baseline of `cargo xtask bench` (python tests/python/pymaster.py --bench ...).

Connections (docs/model.md §4, kinetic-kinematic):
    riser.winch.tension -> tensioner.rod.force     riser.winch.accel -> tensioner.rod.accel
    riser.platform.accel_z -> tensioner.platform.accel_z   riser.disconnected -> tensioner.arv.trigger
    tensioner.piston.velocity -> riser.winch.payout_rate   tensioner.piston.payout -> riser.winch.payout
Parameter link: tensioner.cylinder.force_start -> riser.winch.tension_start (during initialisation).
"""
import argparse
import os
import shutil
import sys
import time

import numpy as np
from fmpy import read_model_description, extract
from fmpy.fmi2 import FMU2Slave

R2T = [("winch.tension", "rod.force"), ("winch.accel", "rod.accel"), ("platform.accel_z", "platform.accel_z")]
T2R = [("piston.velocity", "winch.payout_rate"), ("piston.payout", "winch.payout")]


class Slave:
    def __init__(self, path, name):
        self.md = read_model_description(path)
        self.dir = extract(path)
        self.vars = {v.name: v for v in self.md.modelVariables}
        self.fmu = FMU2Slave(guid=self.md.guid, unzipDirectory=self.dir,
                             modelIdentifier=self.md.coSimulation.modelIdentifier, instanceName=name)
        self.fmu.instantiate()

    def vr(self, name):
        return self.vars[name].valueReference

    def set(self, name, value):
        v = self.vars[name]
        if v.type == "Real":
            self.fmu.setReal([v.valueReference], [float(value)])
        elif v.type in ("Integer", "Enumeration"):
            self.fmu.setInteger([v.valueReference], [int(value)])
        elif v.type == "Boolean":
            self.fmu.setBoolean([v.valueReference], [bool(value)])
        else:
            raise ValueError(f"unsupported type for {name}")

    def get(self, name):
        v = self.vars[name]
        if v.type == "Real":
            return self.fmu.getReal([v.valueReference])[0]
        if v.type in ("Integer", "Enumeration"):
            return self.fmu.getInteger([v.valueReference])[0]
        return self.fmu.getBoolean([v.valueReference])[0]

    def close(self):
        self.fmu.terminate()
        self.fmu.freeInstance()
        shutil.rmtree(self.dir, ignore_errors=True)


def run(fmu_dir, riser_params=None, tensioner_params=None, start=0.0, stop=88.0, step=1e-3, record=None):
    """Run the coupled system; returns (names, array with time first) of the recorded variables."""
    riser = Slave(os.path.join(fmu_dir, "riser_platform.fmu"), "riser")
    tens = Slave(os.path.join(fmu_dir, "dat_tensioner.fmu"), "tensioner")
    record = record or ["riser.winch.tension", "riser.platform.heave", "riser.lmrp.z", "riser.riser.top_tension",
                        "tensioner.piston.stroke", "tensioner.piston.velocity", "tensioner.hpv.p", "tensioner.lpv.p"]
    for s in (riser, tens):
        s.fmu.setupExperiment(startTime=start, stopTime=stop)
    for k, v in (riser_params or {}).items():
        riser.set(k, v)
    for k, v in (tensioner_params or {}).items():
        tens.set(k, v)
    for s in (riser, tens):
        s.fmu.enterInitializationMode()
    riser.set("winch.tension_start", tens.get("cylinder.force_start"))
    # Propagate the connections once (both FMUs start at rest, so one pass settles them).
    for a, b in T2R:
        riser.set(b, tens.get(a))
    for a, b in R2T:
        tens.set(b, riser.get(a))
    tens.set("arv.trigger", riser.get("disconnected"))
    for s in (riser, tens):
        s.fmu.exitInitializationMode()
    for a, b in R2T:
        tens.set(b, riser.get(a))
    tens.set("arv.trigger", riser.get("disconnected"))
    insts = {"riser": riser, "tensioner": tens}
    rec = [(insts[n.split(".", 1)[0]], n.split(".", 1)[1]) for n in record]
    n = int(round((stop - start) / step))
    out = np.empty((n + 1, len(rec) + 1))
    out[0, 0] = start
    out[0, 1:] = [s.get(v) for s, v in rec]
    for k in range(n):
        t = start + k * step
        for a, b in T2R:
            riser.set(b, tens.get(a))
        riser.fmu.doStep(currentCommunicationPoint=t, communicationStepSize=step)
        for a, b in R2T:
            tens.set(b, riser.get(a))
        tens.set("arv.trigger", riser.get("disconnected"))
        tens.fmu.doStep(currentCommunicationPoint=t, communicationStepSize=step)
        out[k + 1, 0] = start + (k + 1) * step
        out[k + 1, 1:] = [s.get(v) for s, v in rec]
    riser.close()
    tens.close()
    return ["time"] + record, out


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--fmu-dir", default=os.environ.get("FMU_DIR", "target/fmu"))
    ap.add_argument("--start", type=float, default=0.0)
    ap.add_argument("--stop", type=float, default=88.0)
    ap.add_argument("--step", type=float, default=1e-3)
    ap.add_argument("--set", action="append", default=[], help="instance.variable=value")
    ap.add_argument("--csv", help="write the results here")
    ap.add_argument("--bench", action="store_true", help="print the wall time as JSON")
    a = ap.parse_args()
    rp, tp = {}, {}
    for s in a.set:
        k, v = s.split("=", 1)
        inst, var = k.split(".", 1)
        val = {"true": 1, "false": 0}.get(v.lower(), v)
        (rp if inst == "riser" else tp)[var] = float(val)
    t0 = time.perf_counter()
    names, out = run(a.fmu_dir, rp, tp, a.start, a.stop, a.step)
    wall = time.perf_counter() - t0
    if a.csv:
        np.savetxt(a.csv, out, delimiter=",", header=",".join(names), comments="", fmt="%.17e")
    if a.bench:
        print('{"wall_time_s": %.6f, "steps": %d}' % (wall, out.shape[0] - 1))
    else:
        print(f"{out.shape[0] - 1} steps in {wall:.2f} s", file=sys.stderr)


if __name__ == "__main__":
    main()

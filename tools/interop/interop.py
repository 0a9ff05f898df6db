"""`cargo xtask interop`: the shipped FMUs and scenario archives in every other co-simulation tool
that is installed, compared with `cosim run --scheme jacobi` (docs/interop.md gives the measure and
the table). Uses the runners of tests/python/peers.py, which the pytests use too.

For each peer found: each FMU alone against FMPy's simulate_fmu (the tensioner's recoil, the riser
in waves), then every archive as shipped over its DefaultExperiment (ecos, should it refuse the
start time, also from t = 0 against `cosim run --start 0`; FMPy also with the initial exchange its
loop leaves out). Prints one line per run as it goes, then the table, then which peers were skipped
and why. Exit code 0 when every run that could be made ran (a difference above the goal is a result,
not a failure: the table says it), 1 when a run failed with an error.

    python tools/interop/interop.py [--peers omsimulator,libcosim,ecos,fmpy] [--scenarios waves-2m,...]
"""
import argparse
import pathlib
import shutil
import sys
import tempfile
import time
import traceback

ROOT = pathlib.Path(__file__).resolve().parents[2]
sys.path.insert(0, str(ROOT / "tests" / "python"))
import peers  # noqa: E402

PEERS = ["libcosim", "ecos", "fmpy", "omsimulator"]


def version(peer):
    """The peer's name and version as the table gives it; raises peers.Missing."""
    from importlib.metadata import version as dist
    if peer == "libcosim":
        peers.libcosim()
        return f"libcosim (libcosimpy {dist('libcosimpy')})"
    if peer == "ecos":
        _, lib = peers.ecos()
        return f"ecos (ecospy {dist('ecospy')}, {lib.version()})"
    if peer == "fmpy":
        return f"FMPy {peers.fmpy().__version__}"
    oms = peers.omsimulator()
    return f"OMSimulator ({oms.version}, from {peers.omsimulator_path() or 'sys.path'})"


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--cosim", default=str(ROOT / "target" / "release" / "cosim"))
    ap.add_argument("--ssp-dir", default=str(ROOT / "target" / "ssp"))
    ap.add_argument("--fmu-dir", default=str(ROOT / "target" / "fmu"))
    ap.add_argument("--peers", default=",".join(PEERS), help="comma-separated subset of " + ",".join(PEERS))
    ap.add_argument("--scenarios", default=",".join(peers.SCENARIOS))
    ap.add_argument("--no-alone", action="store_true", help="skip the runs of each FMU alone")
    a = ap.parse_args()
    wanted = [p for p in a.peers.split(",") if p]
    unknown = set(wanted) - set(PEERS)
    if unknown:
        ap.error(f"unknown peers {sorted(unknown)}; known: {PEERS}")
    ssp_dir, fmu_dir = pathlib.Path(a.ssp_dir), pathlib.Path(a.fmu_dir)
    scenarios = [s for s in a.scenarios.split(",") if s]
    for s in scenarios:
        if not (ssp_dir / f"{s}.ssp").exists():
            sys.exit(f"interop: {ssp_dir / f'{s}.ssp'} does not exist: run `cargo xtask fmu`")

    found, skipped = {}, {}
    for p in wanted:
        try:
            found[p] = version(p)
        except peers.Missing as e:
            skipped[p] = str(e)
    work = pathlib.Path(tempfile.mkdtemp(prefix="cosim-interop-"))
    if "omsimulator" in found:  # its messages to a file, not between the lines below (the runs read them)
        peers.omsimulator().capi.setLogFile(str(work / "omsimulator.log"))
        print(f"interop: OMSimulator's log: {work / 'omsimulator.log'}")
    refs = {}

    def reference(name, start):
        if (name, start) not in refs:
            refs[name, start] = peers.cosim_reference(a.cosim, ssp_dir / f"{name}.ssp", start, work / f"cosim-{name}-{start:g}")
        return refs[name, start]

    rows, failed = [], []

    def record(peer, what, result, detail):
        rows.append((found[peer], what, result, detail))
        print(f"interop: {found[peer]}: {what}: {result} ({detail})", flush=True)

    def attempt(peer, what, fn):
        t0 = time.time()
        try:
            fn()
        except Exception as e:  # a run that fails is a row of the table, and the exit code says so
            failed.append((peer, what))
            record(peer, what, "failed", f"{type(e).__name__}: {e}")
            traceback.print_exc()
        else:
            print(f"interop:   ({time.time() - t0:.1f} s)", flush=True)

    def scenario_row(peer, name, start, peer_rows, note=""):
        diff, counts = peers.compare(reference(name, start), start, peer_rows)
        r, col, t = peers.largest(diff)
        ok = peers.matches(diff, counts)
        equal = all(x == y for x, y in counts.values())
        record(peer, f"{name} from {start:g} s", "matches" if ok else "differs",
               f"{r:.1e} ({col} at {t:.3f} s); contacts {'equal' if equal else 'differ'}: "
               + ", ".join(f"{c.split('.')[0]} {x} (cosim {y})" for c, (x, y) in counts.items()) + note)

    alone = {}  # FMPy's simulate_fmu: the reference of each FMU alone (also when FMPy is not a peer asked for)
    if not a.no_alone:
        try:
            for fmu in peers.ALONE:
                alone[fmu] = peers.alone_fmpy(fmu, fmu_dir / f"{fmu}.fmu")
        except peers.Missing as e:
            print(f"interop: the runs of each FMU alone are skipped: their reference is FMPy's: {e}")
    runners_alone = {
        "libcosim": lambda fmu: peers.alone_libcosim(fmu, fmu_dir / f"{fmu}.fmu"),
        "ecos": lambda fmu: peers.alone_ecos(fmu, fmu_dir / f"{fmu}.fmu"),
        "omsimulator": lambda fmu: peers.alone_omsimulator(fmu, fmu_dir / f"{fmu}.fmu", work / "oms"),
    }

    for peer in [p for p in wanted if p in found]:
        if peer in runners_alone and alone:
            for fmu in peers.ALONE:
                def one(fmu=fmu):
                    d, col = peers.alone_difference(fmu, alone[fmu], runners_alone[peer](fmu))
                    record(peer, f"{fmu} alone ({', '.join(f'{k} {v:g}' for k, v in peers.ALONE[fmu][1].items())}, 3 s)",
                           "same numbers" if d <= peers.ALONE_TOL else "differs", f"{d:.1e} ({col}) against FMPy simulate_fmu")
                attempt(peer, f"{fmu} alone", one)
        for name in scenarios:
            path = ssp_dir / f"{name}.ssp"
            start, stop = peers.default_experiment(path)

            def run(name=name, path=path, start=start, stop=stop):
                if peer == "libcosim":
                    r, t0 = peers.run_libcosim(path, stop)
                    assert t0 == start, f"libcosim started at {t0} s, the file says {start} s"
                    scenario_row(peer, name, start, r)
                elif peer == "ecos":
                    r, error = peers.run_ecos(path, name, start, stop)
                    if r is None:
                        record(peer, f"{name} from {start:g} s", "refused", error)
                        r, error = peers.run_ecos(path, name, 0.0, stop)
                        if r is None:
                            record(peer, f"{name} from 0 s", "refused", error)
                            return
                        scenario_row(peer, name, 0.0, r)
                    else:
                        scenario_row(peer, name, start, r)
                elif peer == "fmpy":
                    scenario_row(peer, name, start, peers.run_fmpy_ssp(path, start, stop))
                    scenario_row(peer, name, start, peers.run_fmpy_ssp(path, start, stop, exchange=True),
                                 note="; with the initial exchange added to FMPy's loop (riser_cosim.fmpy_ssp)")
                else:
                    r, det = peers.run_omsimulator(path, work / "oms")
                    assert (det["start"], det["stop"], det["step"]) == (start, stop, peers.STEP), det
                    warn = f"; OMSimulator warned: {' | '.join(det['warnings'])}" if det["warnings"] else ""
                    errs = f"; OMSimulator errors: {len(det['errors'])}, first {det['errors'][0]}" if det["errors"] else ""
                    scenario_row(peer, name, start, r, note=f"; model {det['model']}, clock drift {det['clock_drift']:.1e} s{warn}{errs}")
            attempt(peer, name, run)

    print("\n| tool | what was run | result | largest difference against cosim (or FMPy alone) |\n|---|---|---|---|")
    for tool, what, result, detail in rows:
        print(f"| {tool} | {what} | {result} | {detail} |")
    for p in PEERS:
        if p not in wanted:
            print(f"interop: {p}: not asked for (--peers)")
        elif p in skipped:
            print(f"interop: {p}: skipped: {skipped[p]}")
    for d in work.iterdir():  # cosim's reference runs and OMSimulator's unpacked archives; the log stays
        if d.is_dir():
            shutil.rmtree(d, ignore_errors=True)
    if failed:
        print(f"interop: {len(failed)} run(s) failed: " + ", ".join(f"{p} {w}" for p, w in failed))
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main())

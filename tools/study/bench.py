"""Benchmarks (DESIGN.md, SPEC.md 5.2-5): the five scenarios at the default scheme and step with `cosim`, and
waves-2m with the FMPy reference master tests/python/pymaster.py in the same run. Writes docs/benchmarks.md.

Run it through `cargo xtask bench` (builds the FMUs and the master, provides the venv):
    python tools/study/bench.py --cosim target/release/cosim --work target/bench [--repeat 3]

Wall time and peak memory come from os.wait4 on the child (getrusage of that process alone); the per-FMU call
times and the master's own overhead come from the run.json statistics of `cosim` (overhead = wall time minus
the time inside FMU calls and minus the result recording).
"""
import argparse
import json
import os
import platform
import re
import subprocess
import sys
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]
SCENARIOS = ["calm-disconnect", "waves-2m", "waves-2m-current", "waves-3.5m", "calm-disconnect-arv"]
# waves-2m for pymaster.py: the values examples/waves-2m.ssd sets (the rest are the FMUs' defaults)
PY_WAVES_2M = ["riser.waves.kind=1", "riser.waves.height=2", "riser.waves.period=10", "riser.current.surface_speed=0",
               "riser.disconnect.time=20", "tensioner.arv.enabled=0"]


def timed_rusage(cmd, cwd):
    t0 = time.perf_counter()
    p = subprocess.Popen(cmd, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, cwd=cwd)
    out = p.stdout.read().decode(errors="replace")
    _, status, ru = os.wait4(p.pid, 0)
    wall = time.perf_counter() - t0
    p.returncode = os.waitstatus_to_exitcode(status)
    return p.returncode, wall, ru.ru_maxrss / 1024.0, out, ru.ru_utime + ru.ru_stime


def machine():
    info = {}
    try:
        ls = subprocess.run(["lscpu"], capture_output=True, text=True).stdout
        for k in ("Model name", "CPU(s)", "Thread(s) per core", "CPU max MHz"):
            m = re.search(rf"^{re.escape(k)}:\s*(.+)$", ls, re.M)
            if m:
                info[k] = m.group(1).strip()
    except FileNotFoundError:
        info["Model name"] = platform.processor()
    try:
        mem = Path("/proc/meminfo").read_text()
        kib = int(re.search(r"MemTotal:\s*(\d+)", mem).group(1))
        info["Memory"] = f"{kib / 1024 / 1024:.1f} GiB"
    except Exception:
        pass
    info["rustc"] = subprocess.run(["rustc", "--version"], capture_output=True, text=True).stdout.strip()
    info["OS"] = f"{platform.system()} {platform.release()}"
    info["Python"] = platform.python_version()
    try:
        import fmpy
        info["FMPy"] = fmpy.__version__
    except Exception:
        pass
    return info


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--cosim", default=str(ROOT / "target" / "release" / "cosim"))
    ap.add_argument("--work", default=str(ROOT / "target" / "bench"))
    ap.add_argument("--doc", default=str(ROOT / "docs" / "benchmarks.md"))
    ap.add_argument("--repeat", type=int, default=3)
    ap.add_argument("--no-python", action="store_true", help="skip the FMPy master")
    a = ap.parse_args()
    work = Path(a.work)
    rows = []
    for sc in SCENARIOS:
        for variant, extra in (("full output", []), ("4 columns", ["--vars", "riser.riser.top_tension,riser.winch.tension,tensioner.piston.stroke,tensioner.piston.velocity"])):
            best = None
            for _ in range(a.repeat):
                out = work / sc / variant.replace(" ", "-")
                cmd = [a.cosim, "run", str(ROOT / "examples" / f"{sc}.ssd"), "--output", str(out), "--quiet"] + extra
                rc, wall, rss, err, cpu = timed_rusage(cmd, ROOT)
                if rc != 0:
                    print(f"bench: {sc} failed: {err[-400:]}", file=sys.stderr)
                    break
                meta = json.loads((out / "run.json").read_text())
                if best is None or wall < best["wall"]:
                    best = {"wall": wall, "rss": rss, "meta": meta, "cpu": cpu}
            if best:
                rows.append((sc, variant, best))
                print(f"bench: {sc} ({variant}): {best['wall']:.2f} s, {best['rss']:.1f} MiB", file=sys.stderr)
    py = None
    if not a.no_python:
        cmd = [sys.executable, str(ROOT / "tests" / "python" / "pymaster.py"), "--bench", "--fmu-dir", str(ROOT / "target" / "fmu"),
               "--step", "0.001", "--start", "-8", "--stop", "80"] + sum((["--set", s] for s in PY_WAVES_2M), [])
        rc, wall, rss, out, cpu = timed_rusage(cmd, ROOT)
        lines = [l for l in out.strip().splitlines() if l.startswith("{")]
        if rc == 0 and lines:
            py = {"inner": json.loads(lines[-1])["wall_time_s"], "wall": wall, "rss": rss}
            print(f"bench: pymaster waves-2m: {py['inner']:.1f} s", file=sys.stderr)
        else:
            print(f"bench: pymaster failed: {out[-400:]}", file=sys.stderr)
    write(a, rows, py, machine())


def write(a, rows, py, mach):
    L = []
    w = L.append
    w("# Benchmarks\n")
    w("Produced by `cargo xtask bench` (tools/study/bench.py); every number below is measured by that command, "
      f"best of {a.repeat} runs per row; do not edit by hand.\n")
    w("## Machine\n")
    for k, v in mach.items():
        w(f"- {k}: {v}")
    w("\nThe machine is shared with other jobs while the benchmark runs; the best of the repeats is reported.\n")
    w("## Scenarios at the default scheme and step\n")
    w("Each scenario as shipped in examples/ (scheme, step and span from the system file's master annotation). "
      "*full output* records every input and output each step (the default); *4 columns* records four "
      "variables (`--vars`). Wall and peak RSS are of the whole `cosim` process (os.wait4 rusage): unpacking, "
      "loading, initialization (static equilibrium), the run and writing the CSV.\n")
    w("| scenario | output | scheme | step [ms] | simulated [s] | process wall [s] | wall / simulated s [ms] | peak RSS [MiB] | "
      "init [s] | run loop [s] | riser doStep [s] | tensioner doStep [s] | get/set [s] | recording [s] | master overhead [s] | overhead [% of loop] | overhead / step [µs] |")
    w("|" + "---|" * 17)
    for sc, variant, b in rows:
        m = b["meta"]
        st = m["statistics"]
        span = m["stop"] - m["start"]
        sl = {s["name"]: s for s in st["slaves"]}
        other = sum(s["other_call_seconds"] for s in st["slaves"])
        w(f"| {sc} | {variant} | {m['scheme']} | {m['step'] * 1e3:g} | {span:g} | {b['wall']:.3f} | {b['wall'] / span * 1e3:.2f} | {b['rss']:.1f} | "
          f"{m.get('initialization_seconds', 0):.3f} | {st['wall_seconds']:.3f} | {sl['riser']['do_step_seconds']:.3f} | "
          f"{sl['tensioner']['do_step_seconds']:.3f} | {other:.3f} | {st['observer_seconds']:.3f} | {st['master_overhead_seconds']:.4f} | "
          f"{100 * st['master_overhead_seconds'] / st['wall_seconds']:.2f} | {st['master_overhead_seconds'] / st['steps'] * 1e6:.2f} |")
    w("")
    w("Per-FMU doStep time per call (µs):\n")
    w("| scenario | riser doStep [µs] | tensioner doStep [µs] |")
    w("|---|---|---|")
    for sc, variant, b in rows:
        if variant != "full output":
            continue
        st = b["meta"]["statistics"]
        sl = {s["name"]: s for s in st["slaves"]}
        w(f"| {sc} | {sl['riser']['do_step_seconds'] / sl['riser']['do_step_calls'] * 1e6:.2f} | "
          f"{sl['tensioner']['do_step_seconds'] / sl['tensioner']['do_step_calls'] * 1e6:.2f} |")
    w("\nMaster overhead is measured as the run loop's wall time minus the time inside FMU calls (doStep, get/set, "
      "state save/restore, as timed by `cosim` around each call) and minus the observers (CSV recording, power-bond "
      "sums), both from run.json; it is not measured with the trivial oscillator FMU. The timers themselves "
      "(two `Instant::now()` per call) are part of it.\n")
    wv = [b for sc, v, b in rows if sc == "waves-2m" and v == "full output"]
    wv4 = [b for sc, v, b in rows if sc == "waves-2m" and v == "4 columns"]
    w("## Headline: waves-2m, Rust master vs the FMPy master\n")
    if wv and py:
        b = wv[0]
        st = b["meta"]["statistics"]
        w(f"- `cosim` (full output): {b['wall']:.3f} s process wall, {st['wall_seconds']:.3f} s run loop for 88 s "
          f"simulated at 1 ms ({88 / st['wall_seconds']:.0f}× real time).")
        if wv4:
            w(f"- `cosim` (4 columns): {wv4[0]['wall']:.3f} s process wall.")
        w(f"- FMPy master tests/python/pymaster.py, same FMUs, same scheme and step, 8 recorded columns: "
          f"{py['inner']:.2f} s for the loop ({py['wall']:.2f} s process wall, peak RSS {py['rss']:.0f} MiB).")
        w(f"- Ratio (FMPy loop / cosim loop): **{py['inner'] / st['wall_seconds']:.1f}×**; the paper needed about "
          f"25 min for 80 s, {1500 / (b['wall'] * 80 / 88):.0f}× our process wall time.")
        goal_wall = b["wall"] < 1.0
        goal_ovh = st["master_overhead_seconds"] / st["wall_seconds"] < 0.02
        w(f"- Goals: waves-2m under 1 s wall: **{'met' if goal_wall else 'missed'}** ({b['wall']:.3f} s); master "
          f"overhead < 2 %: **{'met' if goal_ovh else 'missed'}** ({100 * st['master_overhead_seconds'] / st['wall_seconds']:.2f} %).")
    elif wv:
        w("The FMPy master was not run (--no-python or it failed).")
    Path(a.doc).write_text("\n".join(L) + "\n")
    print(f"bench: wrote {a.doc}", file=sys.stderr)


if __name__ == "__main__":
    main()

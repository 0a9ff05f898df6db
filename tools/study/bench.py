"""Benchmarks (docs/model.md §5.2-5): the five scenarios at the default scheme and step with `cosim`, and
waves-2m with the FMPy reference master tests/python/pymaster.py in the same run. Writes docs/benchmarks.md.

Run it through `cargo xtask bench` (builds the FMUs and the master, provides the venv):
    python tools/study/bench.py --cosim target/release/cosim --work target/bench [--repeat 3]

Wall time and peak memory come from os.wait4 on the child (getrusage of that process alone); the per-FMU call
times and the master's own overhead come from the run.json statistics of `cosim` (overhead = wall time minus
the time inside FMU calls and minus the result recording). The master's overhead is also measured without any
timer: two coupled oscillator test FMUs at 10 us for 10^6 steps (examples/study/bench-oscillators.ssd) against the
same FMUs stepped by a hand-written loop making only the necessary calls (master/examples/oscillator_bench.rs,
`direct`), and on the Modelica Reference FMUs Dahlquist → Feedthrough (examples/study/bench-reference-fmus.ssd,
when they are built into target/reference-fmus/; `chain`). Each physics FMU alone (examples/study/bench-*-alone.ssd)
gives its cost per simulated second. Where `perf` is installed, the master-overhead rows come with a profile
(`perf record -g`, summarised per thread, library and function).
"""
import argparse
import json
import os
import platform
import re
import shutil
import subprocess
import sys
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]
SCENARIOS = ["calm-disconnect", "waves-2m", "waves-2m-current", "waves-3.5m", "calm-disconnect-arv"]
# waves-2m for pymaster.py: the values examples/waves-2m.ssd sets (the rest are the FMUs' defaults)
PY_WAVES_2M = ["riser.waves.kind=1", "riser.waves.height=2", "riser.waves.period=10", "riser.current.surface_speed=0",
               "riser.disconnect.time=28", "riser.waves.phase=5.026548245743669", "tensioner.arv.enabled=0"]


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


def last_line(path):
    """Last line of a file without reading all of it (a large read would grow this process, and the peak RSS that
    os.wait4 reports for later children starts from the size of the forking parent)."""
    with open(path, "rb") as f:
        f.seek(0, os.SEEK_END)
        f.seek(max(0, f.tell() - 4096))
        return f.read().decode(errors="replace").strip().splitlines()[-1]


def best_cosim_run(a, out, system, extra):
    """Best (smallest process wall) of a.repeat runs of `cosim run`; None if a run fails."""
    best = None
    loop_cpu = None
    for _ in range(a.repeat):
        cmd = [a.cosim, "run", str(system), "--output", str(out), "--quiet"] + extra
        rc, wall, rss, err, cpu = timed_rusage(cmd, ROOT)
        if rc != 0:
            print(f"bench: {system.name} {' '.join(extra)} failed: {err[-400:]}", file=sys.stderr)
            return None
        meta = json.loads((out / "run.json").read_text())
        c = meta["statistics"].get("loop_cpu_seconds")
        if c is not None and (loop_cpu is None or c < loop_cpu):
            loop_cpu = c
        if best is None or wall < best["wall"]:
            best = {"wall": wall, "rss": rss, "meta": meta, "cpu": cpu, "last": last_line(out / "results.csv") if (out / "results.csv").exists() else ""}
    # the smallest CPU time of the loop's thread over the repeats (run.json loop_cpu_seconds; None where not measured)
    best["loop_cpu_min"] = loop_cpu
    return best


def oscillators(a, work):
    """Master overhead without timers: cosim on two oscillator FMUs vs the direct loop (same FMUs, same wrapper)."""
    if not Path(a.oscillator_fmu).is_file() or not Path(a.oscillator_bench).is_file():
        print("bench: oscillator FMU or oscillator_bench example missing (run through `cargo xtask bench`)", file=sys.stderr)
        return None
    system = ROOT / "examples" / "study" / "bench-oscillators.ssd"
    c = best_cosim_run(a, work / "oscillators", system, ["--vars", "osc1.x,osc2.x", "--every", "1000"])
    if c is None:
        return None
    steps = c["meta"]["statistics"]["steps"]
    h = c["meta"]["step"]
    direct = direct_loop(a, ["direct", a.oscillator_fmu, str(steps), repr(h)])
    direct_mt = direct_loop(a, ["direct", a.oscillator_fmu, str(steps), repr(h), "threaded"])
    direct_all = direct_loop(a, ["direct", a.oscillator_fmu, str(steps), repr(h), "threaded", "read-all"])
    if direct is None or direct_mt is None or direct_all is None:
        return None
    # every variable recorded at every step, as CSV and as Parquet
    full = {}
    for fmt in ("csv", "parquet"):
        b = best_cosim_run(a, work / f"oscillators-full-{fmt}", system, ["--format", fmt])
        if b:
            full[fmt] = b
    last = c["last"].split(",")
    same = [float(last[1]), float(last[2])] == [direct["osc1.x"], direct["osc2.x"]]
    print(f"bench: oscillators: cosim {c['meta']['statistics']['wall_seconds'] / steps * 1e6:.3f} us/step, "
          f"direct {direct['wall_seconds'] / steps * 1e6:.3f} us/step, same result: {same}", file=sys.stderr)
    cpu = {"cosim": c["loop_cpu_min"], "full": {fmt: b["loop_cpu_min"] for fmt, b in full.items()}}
    prof = {}
    if use_perf(a):
        prof["minimal"] = perf_profile(a, work / "perf-oscillators.data", [a.cosim, "run", str(system), "--output", str(work / "perf-oscillators"), "--quiet", "--vars", "osc1.x,osc2.x", "--every", "1000"], steps)
        prof["parquet"] = perf_profile(a, work / "perf-oscillators-parquet.data", [a.cosim, "run", str(system), "--output", str(work / "perf-oscillators-parquet"), "--quiet", "--format", "parquet"], steps)
        prof["direct"] = perf_profile(a, work / "perf-direct.data", [a.oscillator_bench, "direct", a.oscillator_fmu, str(steps), repr(h)], steps)
        prof["direct-threaded"] = perf_profile(a, work / "perf-direct-threaded.data", [a.oscillator_bench, "direct", a.oscillator_fmu, str(steps), repr(h), "threaded"], steps)
    return {"cosim": c, "direct": direct, "direct_mt": direct_mt, "direct_all": direct_all, "steps": steps, "h": h, "same": same, "full": full, "cpu": cpu, "perf": prof}


def direct_loop(a, args):
    """Best of a.repeat runs of oscillator_bench (wall and CPU minimum taken separately); None if it fails."""
    best = None
    for _ in range(a.repeat):
        r = subprocess.run([a.oscillator_bench] + args, capture_output=True, text=True, cwd=ROOT)
        if r.returncode != 0:
            print(f"bench: oscillator_bench {args[0]} failed: {r.stderr[-400:]}", file=sys.stderr)
            return None
        d = json.loads(r.stdout.strip().splitlines()[-1])
        if best is None:
            best = d
            best["cpu_max"] = d.get("cpu_seconds")
        else:
            best["wall_seconds"] = min(best["wall_seconds"], d["wall_seconds"])
            if d.get("cpu_seconds") is not None and best.get("cpu_seconds") is not None:
                best["cpu_seconds"] = min(best["cpu_seconds"], d["cpu_seconds"])
                best["cpu_max"] = max(best["cpu_max"], d["cpu_seconds"])
    return best


def use_perf(a):
    return not a.no_perf and shutil.which("perf") is not None


PERF_HZ = 4999


def perf_profile(a, data, cmd, steps, repeat=1):
    """`perf record -g` of `cmd`, summarised: samples per (thread, library) and per (thread, library, function).
    Each sample stands for 1/PERF_HZ s of CPU time. With `repeat`, the run whose stepping thread took the fewest
    samples (the least disturbed by other work on the machine). None when perf fails (no permission, no perf)."""
    best = None
    for _ in range(repeat):
        p = perf_profile_once(a, data, cmd, steps)
        if p and (best is None or perf_sum(p) < perf_sum(best)):
            best = p
    if best and repeat > 1:
        best["cmd"] += f" (the least disturbed of {repeat} runs)"
    return best


def perf_profile_once(a, data, cmd, steps):
    r = subprocess.run(["perf", "record", "-F", str(PERF_HZ), "-g", "-o", str(data), "--"] + cmd, capture_output=True, text=True, cwd=ROOT)
    if r.returncode != 0:
        print(f"bench: perf record failed: {r.stderr[-300:]}", file=sys.stderr)
        return None

    def report(fields):
        out = subprocess.run(["perf", "report", "-i", str(data), "--no-children", "--stdio", "-g", "none", "--sort", fields, "-F", "sample," + fields],
                             capture_output=True, text=True, cwd=ROOT).stdout
        rows = []
        for line in out.splitlines():
            if line.startswith("#") or not line.strip():
                continue
            parts = re.split(r"\s{2,}", line.strip(), maxsplit=fields.count(",") + 1)
            if len(parts) >= 2 and parts[0].isdigit():
                rows.append((int(parts[0]), *[p.strip() for p in parts[1:]]))
        return rows

    by_dso = report("comm,dso")
    by_sym = report("comm,dso,sym")
    total = sum(r[0] for r in by_dso)
    if not total:
        return None
    main_comm = Path(cmd[0]).name[:15]
    cmd_text = " ".join(rel(c) for c in ["perf", "record", "-F", str(PERF_HZ), "-g", "--"] + cmd)
    return {"total": total, "by_dso": by_dso, "by_sym": by_sym, "steps": steps, "main": main_comm, "cmd": cmd_text}


def rel(c):
    """A command-line word with the repository root left out (the doc names no paths outside it)."""
    c = str(c)
    return c[len(str(ROOT)) + 1:] if c.startswith(str(ROOT) + os.sep) else c


def dso_name(d):
    return {"[kernel.kallsyms]": "kernel", "[vdso]": "vdso (clock)"}.get(d, d)


def perf_table(w, prof, title, n_sym=8):
    """Markdown: CPU per communication step by thread and library, and the master's own top functions."""
    if not prof:
        w(f"{title}: no profile (perf failed or is not installed).\n")
        return
    us = lambda n: n / PERF_HZ / prof["steps"] * 1e6
    w(f"{title} — `{prof['cmd']}`, {prof['total']} samples at {PERF_HZ} Hz (each sample ≈ {1e6 / PERF_HZ:.0f} µs of CPU), per communication step:\n")
    w("| thread | library | share of samples | CPU per step [µs] |")
    w("|---|---|---|---|")
    for n, comm, dso in sorted(prof["by_dso"], key=lambda r: -r[0]):
        if n / prof["total"] < 0.005:
            continue
        thread = "stepping (main)" if comm == prof["main"] else comm
        w(f"| {thread} | {dso_name(dso)} | {100 * n / prof['total']:.1f} % | {us(n):.3f} |")
    own = [(n, comm, sym) for n, comm, dso, *sym in prof["by_sym"] if dso == prof["main"] and comm == prof["main"]]
    if own:
        w("")
        w("| function of the master (stepping thread) | share of samples | CPU per step [µs] |")
        w("|---|---|---|")
        for n, comm, sym in sorted(own, key=lambda r: -r[0])[:n_sym]:
            name = sym[0].replace("[.] ", "") if sym else "?"
            w(f"| `{name.replace('|', '/')}` | {100 * n / prof['total']:.1f} % | {us(n):.3f} |")
    w("")


def perf_sum(prof, comm=None, dsos=None):
    """CPU per step [µs] of the samples in thread `comm` (main: None) and libraries `dsos` (all: None)."""
    if not prof:
        return None
    c = prof["main"] if comm is None else comm
    n = sum(r[0] for r in prof["by_dso"] if r[1] == c and (dsos is None or r[2] in dsos))
    return n / PERF_HZ / prof["steps"] * 1e6


REF_SYSTEM = ROOT / "examples" / "study" / "bench-reference-fmus.ssd"
REF_FMUS = ("Dahlquist.fmu", "Feedthrough.fmu")
REF_DIR = ROOT / "target" / "reference-fmus"


def reference_fmus(a, work):
    """The Reference FMUs Dahlquist → Feedthrough at 1 ms: cosim against the `chain` loop. A dict with "skipped" (the
    reason) when they are not built or do not run."""
    src = Path(a.reference_fmus)
    missing = [f for f in REF_FMUS if not (src / f).is_file()]
    if missing:
        return {"skipped": f"{' and '.join(missing)} not found in {rel(src)}/ (build them as described below, or point "
                           f"--reference-fmus or REFERENCE_FMUS at the folder that holds them)"}
    if not Path(a.oscillator_bench).is_file():
        return {"skipped": "the oscillator_bench example is not built (run through `cargo xtask bench`)"}
    REF_DIR.mkdir(parents=True, exist_ok=True)
    for f in REF_FMUS:
        if (src / f).resolve() != (REF_DIR / f).resolve():
            shutil.copyfile(src / f, REF_DIR / f)
    minimal = ["--vars", "feedthrough.Float64_continuous_output", "--every", "1000"]
    c = best_cosim_run(a, work / "reference-fmus", REF_SYSTEM, minimal)
    if c is None:
        return {"skipped": "cosim could not run them (they must be the FMI 2.0 Co-Simulation build: FMI_VERSION=2)"}
    steps, h = c["meta"]["statistics"]["steps"], c["meta"]["step"]
    d = direct_loop(a, ["chain", str(REF_DIR / "Dahlquist.fmu"), "x", str(REF_DIR / "Feedthrough.fmu"), "Float64_continuous_input",
                        "Float64_continuous_output", str(steps), repr(h), "a.k=0.001"])
    if d is None:
        return {"skipped": "the chain loop (oscillator_bench chain) failed on them"}
    d_all = direct_loop(a, ["chain", str(REF_DIR / "Dahlquist.fmu"), "x", str(REF_DIR / "Feedthrough.fmu"), "Float64_continuous_input",
                            "Float64_continuous_output", str(steps), repr(h), "a.k=0.001", "threaded", "read-all"])
    cpu = c["loop_cpu_min"]
    full = {}
    for fmt in ("csv", "parquet"):
        b = best_cosim_run(a, work / f"reference-fmus-full-{fmt}", REF_SYSTEM, ["--format", fmt])
        if b:
            full[fmt] = b
    full_cpu = {fmt: b["loop_cpu_min"] for fmt, b in full.items()}
    last = c["last"].split(",")
    same = float(last[1]) == d["output"]
    prof = prof_pq = None
    if use_perf(a):
        prof = perf_profile(a, work / "perf-reference-fmus.data", [a.cosim, "run", str(REF_SYSTEM), "--output", str(work / "perf-reference-fmus"), "--quiet"] + minimal, steps)
        prof_pq = perf_profile(a, work / "perf-reference-fmus-parquet.data", [a.cosim, "run", str(REF_SYSTEM), "--output", str(work / "perf-reference-fmus-parquet"), "--quiet", "--format", "parquet"], steps)
    print(f"bench: Reference FMUs: cosim {c['meta']['statistics']['wall_seconds'] / steps * 1e6:.3f} us/step, "
          f"chain {d['wall_seconds'] / steps * 1e6:.3f} us/step, same result: {same}", file=sys.stderr)
    return {"cosim": c, "direct": d, "direct_all": d_all, "cpu": cpu, "full": full, "full_cpu": full_cpu, "steps": steps, "h": h, "same": same, "perf": prof, "perf_parquet": prof_pq}


def waves_pairs(a, work, pairs=5):
    """waves-2m with full output and with four columns, one after the other, `pairs` times: each pair's runs meet
    nearly the same load from other jobs. Per pair the ratios of the loop's wall and of its thread's CPU time."""
    out = []
    for _ in range(pairs):
        pair = {}
        for variant, extra in (("full output", []), ("4 columns", ["--vars", FOUR_COLUMNS])):
            o = work / f"pairs-{variant.replace(' ', '-')}"
            rc, wall, rss, err, cpu = timed_rusage([a.cosim, "run", str(ROOT / "examples" / "waves-2m.ssd"), "--output", str(o), "--quiet"] + extra, ROOT)
            if rc != 0:
                return out
            st = json.loads((o / "run.json").read_text())["statistics"]
            pair[variant] = (wall, st["wall_seconds"], st.get("loop_cpu_seconds"))
        out.append(pair)
    return out


def waves_profiles(a, work):
    """perf profiles of waves-2m with full output and with four columns (what the full output costs, and where)."""
    if not use_perf(a):
        return {}
    out = {}
    for variant, extra in (("full output", []), ("4 columns", ["--vars", FOUR_COLUMNS])):
        tag = variant.replace(" ", "-")
        cmd = [a.cosim, "run", str(ROOT / "examples" / "waves-2m.ssd"), "--output", str(work / f"perf-waves-{tag}"), "--quiet"] + extra
        out[variant] = perf_profile(a, work / f"perf-waves-{tag}.data", cmd, 88000, repeat=a.repeat)
    return out


FOUR_COLUMNS = "riser.riser.top_tension,riser.winch.tension,tensioner.piston.stroke,tensioner.piston.velocity"


ALONE = [("riser", "riser_platform", "bench-riser-alone", [], "30 (reference)"),
         ("riser", "riser_platform", "bench-riser-alone", ["--set", "riser.riser.n_segments=60"], "60"),
         ("tensioner", "dat_tensioner", "bench-tensioner-alone", [], "-")]


def fmus_alone(a, work):
    rows = []
    for inst, fmu, sysname, extra, seg in ALONE:
        tag = sysname + ("-60" if extra else "")
        b = best_cosim_run(a, work / tag, ROOT / "examples" / "study" / f"{sysname}.ssd", extra)
        if b:
            rows.append((inst, fmu, seg, b))
            print(f"bench: {tag}: {b['wall']:.2f} s", file=sys.stderr)
    return rows


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--cosim", default=str(ROOT / "target" / "release" / "cosim"))
    ap.add_argument("--work", default=str(ROOT / "target" / "bench"))
    ap.add_argument("--doc", default=str(ROOT / "docs" / "benchmarks.md"))
    ap.add_argument("--repeat", type=int, default=3)
    ap.add_argument("--no-python", action="store_true", help="skip the FMPy master")
    ap.add_argument("--oscillator-bench", default=str(ROOT / "target" / "release" / "examples" / "oscillator_bench"))
    ap.add_argument("--oscillator-fmu", default=str(ROOT / "target" / "bench" / "oscillator.fmu"))
    ap.add_argument("--reference-fmus", default=os.environ.get("REFERENCE_FMUS", str(REF_DIR)),
                    help="folder with the Reference FMUs Dahlquist.fmu and Feedthrough.fmu, FMI 2.0 CS (default $REFERENCE_FMUS, else target/reference-fmus)")
    ap.add_argument("--no-perf", action="store_true", help="no perf profiles")
    ap.add_argument("--no-sweeps", action="store_true", help="no sweep throughput (tools/study/bench_sweep.py)")
    a = ap.parse_args()
    work = Path(a.work)
    rows = []
    for sc in SCENARIOS:
        for variant, extra in (("full output", []), ("4 columns", ["--vars", FOUR_COLUMNS])):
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
    osc = oscillators(a, work)
    alone = fmus_alone(a, work)
    ref = reference_fmus(a, work)
    if "skipped" in ref:
        print(f"bench: Reference FMUs skipped: {ref['skipped']}", file=sys.stderr)
    wprof = waves_profiles(a, work)
    wprof["pairs"] = waves_pairs(a, work)
    jac = {}
    for scheme in ("jacobi", "jacobi-parallel"):
        b = best_cosim_run(a, work / "jacobi" / scheme, ROOT / "examples" / "waves-2m.ssd", ["--scheme", scheme])
        if b:
            jac[scheme] = b
            print(f"bench: waves-2m {scheme}: {b['wall']:.2f} s", file=sys.stderr)
    py = None
    if not a.no_python:
        cmd = [sys.executable, str(ROOT / "tests" / "python" / "pymaster.py"), "--bench", "--fmu-dir", str(ROOT / "target" / "fmu"),
               "--step", "0.001", "--start", "0", "--stop", "88"] + sum((["--set", s] for s in PY_WAVES_2M), [])
        rc, wall, rss, out, cpu = timed_rusage(cmd, ROOT)
        lines = [l for l in out.strip().splitlines() if l.startswith("{")]
        if rc == 0 and lines:
            py = {"inner": json.loads(lines[-1])["wall_time_s"], "wall": wall, "rss": rss}
            print(f"bench: pymaster waves-2m: {py['inner']:.1f} s", file=sys.stderr)
        else:
            print(f"bench: pymaster failed: {out[-400:]}", file=sys.stderr)
    sweeps = None
    if not a.no_sweeps:
        # the sweep throughput (tools/study/bench_sweep.py: local and Dask, 1 and 2 workers)
        r = subprocess.run([sys.executable, str(ROOT / "tools" / "study" / "bench_sweep.py")], capture_output=True, text=True,
                           env={**os.environ, "COSIM_BIN": a.cosim})
        if r.returncode == 0:
            sweeps = r.stdout.strip()
            print("bench: sweeps measured", file=sys.stderr)
        else:
            print(f"bench: the sweep benchmark failed: {r.stderr[-400:]}", file=sys.stderr)
    write(a, rows, py, machine(), osc, alone, jac, ref, wprof)
    if sweeps:
        with open(a.doc, "a") as f:
            f.write("\n" + sweeps + "\n")


def write(a, rows, py, mach, osc=None, alone=(), jac=None, ref=None, wprof=None):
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
    w("\nMaster overhead in this table is the run loop's wall time minus the time inside FMU calls (doStep, get/set, "
      "state save/restore) and minus the observers (CSV recording, power-bond sums), both from run.json. `cosim` "
      "times the calls on every 64th communication step only and weights them by 64 (the clock costs about as much "
      "as a get/set call); the figure is a small difference of large sampled numbers and it absorbs the time the "
      "process is descheduled on this shared machine, so it is noisy. The measurement without any timer follows.\n")
    wave = [b for sc, v, b in rows if sc == "waves-2m" and v == "full output"]
    if osc:
        c, d, n = osc["cosim"], osc["direct"], osc["steps"]
        st = c["meta"]["statistics"]
        calls = sum(x["do_step_seconds"] + x["other_call_seconds"] for x in st["slaves"])
        raw = st["wall_seconds"] - calls - st["observer_seconds"]
        per_c = st["wall_seconds"] / n * 1e6
        per_d = d["wall_seconds"] / n * 1e6
        ovh = per_c - per_d
        w("## Master overhead with two oscillator FMUs\n")
        w(f"examples/study/bench-oscillators.ssd: two coupled oscillator test FMUs (tests/fmu-oscillator; kinetic–kinematic "
          f"exchange, one real link each way), Gauss–Seidel, h = {osc['h'] * 1e6:g} µs, {n} communication steps, 2 of 2000 "
          f"rows recorded (`--vars osc1.x,osc2.x --every 1000`). The reference is master/examples/oscillator_bench.rs "
          f"`direct`: the same FMU loaded and called through the same wrapper (`cosim::import::Instance`, status checks "
          f"included) by a hand-written loop making only the six calls a step needs (set, doStep, get per FMU), no "
          f"timers, no observer. Its end state equals `cosim`'s last row bit for bit: **{'yes' if osc['same'] else 'NO'}**.\n")
        w("| measure | per communication step [µs] |")
        w("|---|---|")
        w(f"| `cosim` run loop (wall / steps) | {per_c:.3f} |")
        w(f"| direct loop: two doSteps + four get/set, no master (wall / steps) | {per_d:.3f} |")
        w(f"| **master overhead = difference** | **{ovh:.3f}** |")
        w(f"| of which observer call (recording, sampled), from run.json | {st['observer_seconds'] / n * 1e6:.3f} |")
        w(f"| run.json: FMU calls (sampled timers) | {calls / n * 1e6:.3f} |")
        w(f"| run.json: wall − calls − observer (unclamped) | {raw / n * 1e6:.3f} |")
        for fmt, b in osc.get("full", {}).items():
            fst = b["meta"]["statistics"]
            w(f"| every variable at every step, {fmt.upper()}: run loop − direct loop | {fst['wall_seconds'] / fst['steps'] * 1e6 - per_d:.3f} |")
        oc = osc.get("cpu", {})
        d_cpu, dmt_cpu = d.get("cpu_seconds"), osc["direct_mt"].get("cpu_seconds")
        ovh_cpu = ovh_cpu_mt = None
        if oc.get("cosim") is not None and d_cpu is not None and dmt_cpu is not None:
            c_cpu = oc["cosim"] / n * 1e6
            ovh_cpu, ovh_cpu_mt = c_cpu - d_cpu / n * 1e6, c_cpu - dmt_cpu / n * 1e6
            w(f"| CPU time of the stepping thread: `cosim` run loop (run.json loop_cpu_seconds / steps) | {c_cpu:.3f} |")
            w(f"| CPU time: direct loop | {d_cpu / n * 1e6:.3f} |")
            w(f"| CPU time: direct loop after starting a second thread (`direct … threaded`) | {dmt_cpu / n * 1e6:.3f} |")
            w(f"| **master overhead by CPU time, against the direct loop** | **{ovh_cpu:.3f}** |")
            w(f"| **master overhead by CPU time, against the threaded direct loop** | **{ovh_cpu_mt:.3f}** |")
            dall_cpu = osc["direct_all"].get("cpu_seconds")
            if dall_cpu is not None:
                w(f"| CPU time: threaded direct loop reading every input and output each step (`threaded read-all`) | {dall_cpu / n * 1e6:.3f} |")
                for fmt, cpu in oc.get("full", {}).items():
                    if cpu is not None:
                        w(f"| **every variable at every step, {fmt.upper()}: stepping thread's CPU − that of the read-all loop** | **{(cpu - dall_cpu) / n * 1e6:.3f}** |")
        w("")
        w("The wall-time rows take the best of the repeats and absorb the time a thread waits for a core on this shared "
          "machine (the other jobs' builds), so they differ from run to run by more than the overhead itself; the CPU-time "
          "rows count only the stepping thread's own time (CLOCK_THREAD_CPUTIME_ID over the loop, on both sides). "
          "The threaded direct loop starts and ends one thread before it loads the FMUs: a process that has ever had a "
          "second thread stays multi-threaded for glibc's malloc, which then takes its arena lock on every allocation "
          "its per-thread cache does not serve (in glibc 2.36 every calloc). The oscillator FMU allocates about 20 "
          "times per step (16 calloc, 4 malloc, 20 free, counted with `perf probe` on libc), and `cosim` always has "
          "threads (the results writer, the Ctrl-C watcher), so that cost is the FMU's in any threaded host, not the "
          "master's; the comparison with the threaded loop leaves it out.")
        w("")
        pr = osc.get("perf", {})
        if pr:
            libc = ("libc.so.6",)
            vals = {k: (perf_sum(v), perf_sum(v, dsos=libc)) for k, v in pr.items() if v}
            if all(k in vals for k in ("minimal", "direct", "direct-threaded")):
                w(f"Profiles of the same runs (`perf record -g`, CPU of the stepping thread per step): `cosim` "
                  f"{vals['minimal'][0]:.3f} µs of which {vals['minimal'][1]:.3f} in libc (malloc/free of the FMU); "
                  f"direct loop {vals['direct'][0]:.3f} ({vals['direct'][1]:.3f} in libc); threaded direct loop "
                  f"{vals['direct-threaded'][0]:.3f} ({vals['direct-threaded'][1]:.3f} in libc).\n")
            perf_table(w, pr.get("minimal"), "Oscillator pair, minimal recording")
            perf_table(w, pr.get("parquet"), "Oscillator pair, every variable in Parquet")
        pq_cpu = oc.get("full", {}).get("parquet")
        dall_cpu = osc["direct_all"].get("cpu_seconds")
        pq_ovh = (pq_cpu - dall_cpu) / n * 1e6 if pq_cpu is not None and dall_cpu is not None else None
        spreads = [(x["cpu_max"] - x["cpu_seconds"]) / n * 1e6 for x in (d, osc["direct_mt"], osc["direct_all"])
                   if x.get("cpu_seconds") is not None and x.get("cpu_max") is not None]
        spread = max(spreads) if spreads else None
        verdict = lambda v, goal: "not resolved" if v is None or (spread is not None and spread > goal) else ("met" if v <= goal else "missed")
        w(f"Goals (issue 14): ≤ 0.1 µs per step with minimal recording: **{verdict(ovh_cpu_mt, 0.1)}** by the CPU time "
          f"against the threaded loop{f' ({ovh_cpu_mt:.3f} µs)' if ovh_cpu_mt is not None else ''}; ≤ 0.3 µs with every "
          f"variable recorded in Parquet: **{verdict(pq_ovh, 0.3)}** by the stepping thread's CPU time against the loop "
          "that reads the same variables (what the FMUs cost to be read is theirs)"
          + (f" ({pq_ovh:.3f} µs)" if pq_ovh is not None else "") + ". "
          + (f"This FMU cannot resolve a tenth of a microsecond here: the direct loops' own CPU time varied by up to "
             f"{spread:.3f} µs per step between their {a.repeat} repeats in this run (an FMU that allocates 20 times a step "
             "depends on the allocator's and the caches' state, and the other jobs on this machine share its caches), so "
             "the goals are judged on the Reference FMUs below, whose steps cost a few nanoseconds and do not allocate. "
             if spread is not None and spread > 0.1 else "")
          + "The Parquet encoding and the file writes run on the writer thread, on the other core (its samples are the "
          "`results.parquet` rows of the profile above): they cost wall time only when no core is free for them.")
        w("")
        w("The doStep of this test FMU is not free (it computes a small matrix exponential, with heap allocations, about "
          "1 µs), which is why the direct loop is near 2 µs. The run.json figure is biased low for such short calls: on "
          "a timed step the clock reads fall partly inside the timed intervals and are multiplied by the sampling weight, "
          "so the difference measurement above is the one to use.")
        if wave:
            ws = wave[0]["meta"]["statistics"]
            share = 100 * ovh * ws["steps"] * 1e-6 / ws["wall_seconds"]
            w(f"\nApplied to waves-2m ({ws['steps']} steps, run loop {ws['wall_seconds']:.3f} s, full output): "
              f"{ovh:.3f} µs × {ws['steps']} = {ovh * ws['steps'] * 1e-6:.4f} s, **{share:.2f} % of the run loop**. The "
              "waves-2m exchange has five real links and one Boolean (grouped into one get and one set per FMU and type, "
              "plus the Boolean's own get and set), so its per-step overhead may be somewhat larger than with one link "
              "each way; the run.json column of the scenario table is the other, timer-based estimate.\n")
    if ref is not None:
        write_reference(w, ref)
    if alone:
        w("## Each physics FMU alone\n")
        w("examples/study/bench-riser-alone.ssd and bench-tensioner-alone.ssd: one component, no connections, the "
          "waves-2m parameters, span and step (88 s at 1 ms, Gauss–Seidel with a single slave); the inputs keep their "
          "start values: for the riser zero payout (fixed winch), for the tensioner the static holding rod force and no "
          "platform motion (the piston at rest, so its doStep is cheaper than in the coupled runs above, where the "
          "piston moves). 60 segments: `--set riser.riser.n_segments=60`. Full output recorded.\n")
        w("| FMU | segments | process wall [s] | run loop [s] | wall / simulated s [ms] | loop / simulated s [ms] | doStep [s] | doStep / call [µs] | recording [s] |")
        w("|---|---|---|---|---|---|---|---|---|")
        for inst, fmu, seg, b in alone:
            m = b["meta"]
            st = m["statistics"]
            span = m["stop"] - m["start"]
            sl = {x["name"]: x for x in st["slaves"]}[inst]
            w(f"| {fmu} | {seg} | {b['wall']:.3f} | {st['wall_seconds']:.3f} | {b['wall'] / span * 1e3:.2f} | "
              f"{st['wall_seconds'] / span * 1e3:.2f} | {sl['do_step_seconds']:.3f} | "
              f"{sl['do_step_seconds'] / sl['do_step_calls'] * 1e6:.2f} | {st['observer_seconds']:.3f} |")
        w("")
    if jac and len(jac) == 2:
        seq, par = jac["jacobi"], jac["jacobi-parallel"]
        work = Path(a.work)
        same = (work / "jacobi" / "jacobi" / "results.csv").read_bytes() == (work / "jacobi" / "jacobi-parallel" / "results.csv").read_bytes()
        w("## Parallel Jacobi on waves-2m\n")
        w("`--scheme jacobi-parallel` steps each instance on a thread of its own (`--scheme jacobi`: one after the "
          "other), full output, best of the repeats:\n")
        w("| scheme | process wall [s] | run loop [s] | riser fmi2DoStep [µs/step] | tensioner fmi2DoStep [µs/step] |")
        w("|---|---|---|---|---|")
        for name, b in (("jacobi", seq), ("jacobi-parallel", par)):
            st = b["meta"]["statistics"]
            per = {sl["name"]: sl["do_step_seconds"] / sl["do_step_calls"] * 1e6 for sl in st["slaves"]}
            w(f"| {name} | {b['wall']:.3f} | {st['wall_seconds']:.3f} | {per.get('riser', 0):.2f} | {per.get('tensioner', 0):.2f} |")
        w(f"\nRatio parallel / sequential: **{par['wall'] / seq['wall']:.2f}×**; results.csv "
          f"{'byte-identical' if same else 'DIFFERENT'}. The tensioner's step costs a few microseconds, less than "
          "handing a job to a thread and waiting for it (the hand-off polls about 10 µs before it blocks: a blocking "
          "one waits for a sleeping core on an idle machine, a spinning one starves the thread it waits for on a busy "
          "one); parallel stepping pays only when each "
          "instance's step costs well above that, so `jacobi` stays sequential and `jacobi-parallel` is opt-in.\n")
    wv = [b for sc, v, b in rows if sc == "waves-2m" and v == "full output"]
    wv4 = [b for sc, v, b in rows if sc == "waves-2m" and v == "4 columns"]
    if wv and wv4:
        write_full_vs_four(w, wv[0], wv4[0], wprof or {})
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
        osc_share = None
        if osc:
            ovh_us = (osc["cosim"]["meta"]["statistics"]["wall_seconds"] - osc["direct"]["wall_seconds"]) / osc["steps"] * 1e6
            osc_share = 100 * ovh_us * st["steps"] * 1e-6 / st["wall_seconds"]
        goal_ovh = st["master_overhead_seconds"] / st["wall_seconds"] < 0.02
        w(f"- Goals: waves-2m under 1 s wall: **{'met' if goal_wall else 'missed'}** ({b['wall']:.3f} s); master "
          f"overhead < 2 %: **{'met' if goal_ovh else 'missed'}** by the run.json figure "
          f"({100 * st['master_overhead_seconds'] / st['wall_seconds']:.2f} %)" + (
              f"; by the oscillator measurement {osc_share:.2f} % (**{'met' if osc_share < 2 else 'missed'}**)." if osc_share is not None else "."))
    elif wv:
        w("The FMPy master was not run (--no-python or it failed).")
    Path(a.doc).write_text("\n".join(L) + "\n")
    print(f"bench: wrote {a.doc}", file=sys.stderr)


def write_reference(w, ref):
    w("## Master overhead on the Reference FMUs\n")
    w("examples/study/bench-reference-fmus.ssd: the Modelica Reference FMUs Dahlquist (x′ = −k x, k = 0.001, one state, "
      "a fixed solver step of 0.1 s) feeding Feedthrough (its output is its input), FMI 2.0 Co-Simulation, Gauss–Seidel at "
      "1 ms for 1000 s (10⁶ communication steps). Neither FMU allocates memory in a step, and a step of either costs a few "
      "nanoseconds, so the run is nearly all master. The reference is master/examples/oscillator_bench.rs `chain`: the "
      "same FMUs through the same wrapper (`cosim::import::Instance`), a hand-written loop making only the four calls a "
      "step needs (doStep, get x, set the input, doStep). Minimal recording: `--vars feedthrough.Float64_continuous_output "
      "--every 1000`.\n")
    if "skipped" in ref:
        w(f"**Skipped in this run:** {ref['skipped']}.\n")
    else:
        c, d, n = ref["cosim"], ref["direct"], ref["steps"]
        st = c["meta"]["statistics"]
        per_c, per_d = st["wall_seconds"] / n * 1e6, d["wall_seconds"] / n * 1e6
        w(f"Its end value equals `cosim`'s last row bit for bit: **{'yes' if ref['same'] else 'NO'}**.\n")
        w("| measure | per communication step [µs] |")
        w("|---|---|")
        w(f"| `cosim` run loop (wall / steps) | {per_c:.3f} |")
        w(f"| chain loop: two doSteps, one get, one set, no master (wall / steps) | {per_d:.3f} |")
        w(f"| **master overhead by wall time = difference** | **{per_c - per_d:.3f}** |")
        ovh_cpu = None
        if ref.get("cpu") is not None and d.get("cpu_seconds") is not None:
            ovh_cpu = (ref["cpu"] - d["cpu_seconds"]) / n * 1e6
            w(f"| CPU time of the stepping thread: `cosim` run loop | {ref['cpu'] / n * 1e6:.3f} |")
            w(f"| CPU time: chain loop | {d['cpu_seconds'] / n * 1e6:.3f} |")
            w(f"| **master overhead by CPU time** | **{ovh_cpu:.3f}** |")
        da = ref.get("direct_all") or {}
        if da.get("cpu_seconds") is not None:
            w(f"| CPU time: chain loop reading every input and output each step (`threaded read-all`) | {da['cpu_seconds'] / n * 1e6:.3f} |")
        pq_ovh = None
        for fmt, b in ref.get("full", {}).items():
            fst = b["meta"]["statistics"]
            w(f"| every variable at every step, {fmt.upper()} (wall): run loop − chain loop | {fst['wall_seconds'] / fst['steps'] * 1e6 - per_d:.3f} |")
            cpu = ref.get("full_cpu", {}).get(fmt)
            if cpu is not None and da.get("cpu_seconds") is not None:
                o = (cpu - da["cpu_seconds"]) / n * 1e6
                pq_ovh = o if fmt == "parquet" else pq_ovh
                w(f"| **every variable at every step, {fmt.upper()} (stepping thread's CPU): run loop − read-all chain loop** | **{o:.3f}** |")
        w("")
        best = min(x for x in (per_c - per_d, ovh_cpu) if x is not None)
        w(f"Goals (issue 14): ≤ 0.1 µs per step with minimal recording: **{'met' if ovh_cpu is not None and ovh_cpu <= 0.1 else 'missed'}** "
          f"by the CPU time, **{'met' if per_c - per_d <= 0.1 else 'missed'}** by the wall time (best {best:.3f} µs); ≤ 0.3 µs with every "
          f"variable in Parquet: **{'met' if pq_ovh is not None and pq_ovh <= 0.3 else 'missed'}** by the stepping thread's CPU against the "
          "read-all loop" + (f" ({pq_ovh:.3f} µs)" if pq_ovh is not None else "") + ". Reading every variable is the FMUs' cost: "
          "Feedthrough copies its String input to its String output (strncpy of its whole buffer) on every fmi2Get call, "
          "which the profile shows as libc time.\n")
        perf_table(w, ref.get("perf"), "Profile, minimal recording")
        perf_table(w, ref.get("perf_parquet"), "Profile, every variable in Parquet")
    w("To build the Reference FMUs (their sources are public, from the Modelica Association's Reference-FMUs project; "
      "nothing of them is kept in this repository): get the sources, then, in their folder, with CMake and a C compiler, "
      "configure an FMI 2.0 build in a folder of its own and build the two targets:\n")
    w("```sh")
    w("cmake -S . -B build/fmi2 -DFMI_VERSION=2 -DCMAKE_BUILD_TYPE=Release")
    w("cmake --build build/fmi2 --target Dahlquist Feedthrough")
    w("```\n")
    w("The FMUs are written to `build/fmi2/fmus/Dahlquist.fmu` and `Feedthrough.fmu` (binaries for linux64). Copy the two "
      "files into `target/reference-fmus/` of this repository, or give their folder to the benchmark "
      "(`REFERENCE_FMUS=/that/folder cargo xtask bench`; tools/study/bench.py `--reference-fmus`), which copies them there "
      "(examples/study/bench-reference-fmus.ssd points at that folder). Without them the benchmark skips this section and "
      "says why. The build must be FMI 2.0 (`-DFMI_VERSION=2`): the default build is FMI 3.0, which `cosim` does not load.\n")


def write_full_vs_four(w, full, four, prof):
    fs, ss = full["meta"]["statistics"], four["meta"]["statistics"]
    n = fs["steps"]
    w("## waves-2m: full output against four columns\n")
    w("From the scenario table (best of the repeats): every input and output recorded (52 columns, the default) against "
      "`--vars` with four.\n")
    w("| measure | full output | 4 columns | ratio |")
    w("|---|---|---|---|")
    w(f"| process wall [s] | {full['wall']:.3f} | {four['wall']:.3f} | {full['wall'] / four['wall']:.2f}× |")
    w(f"| run loop wall [s] | {fs['wall_seconds']:.3f} | {ss['wall_seconds']:.3f} | {fs['wall_seconds'] / ss['wall_seconds']:.2f}× |")
    if fs.get("loop_cpu_seconds") and ss.get("loop_cpu_seconds"):
        w(f"| stepping thread's CPU over the loop [s] | {fs['loop_cpu_seconds']:.3f} | {ss['loop_cpu_seconds']:.3f} | {fs['loop_cpu_seconds'] / ss['loop_cpu_seconds']:.2f}× |")
    w(f"| process CPU, all threads [s] | {full['cpu']:.3f} | {four['cpu']:.3f} | {full['cpu'] / four['cpu']:.2f}× |")
    gs = lambda st: sum(x["other_call_seconds"] for x in st["slaves"])
    ds = lambda st: sum(x["do_step_seconds"] for x in st["slaves"])
    w(f"| FMU doStep calls (run.json, sampled timers) [s] | {ds(fs):.3f} | {ds(ss):.3f} | {ds(fs) / max(ds(ss), 1e-9):.2f}× |")
    w(f"| FMU get/set calls (run.json, sampled timers) [s] | {gs(fs):.3f} | {gs(ss):.3f} | {gs(fs) / max(gs(ss), 1e-9):.2f}× |")
    w(f"| observers: recording, bonds, criteria (run.json) [s] | {fs['observer_seconds']:.3f} | {ss['observer_seconds']:.3f} | {fs['observer_seconds'] / max(ss['observer_seconds'], 1e-9):.2f}× |")
    w("")
    pairs = prof.get("pairs") or []
    if pairs:
        import statistics
        r = lambda k: [p["full output"][k] / p["4 columns"][k] for p in pairs if p["full output"][k] and p["4 columns"][k]]
        med = {k: statistics.median(r(k)) for k in (0, 1, 2) if r(k)}
        w(f"The same two runs one right after the other, {len(pairs)} times (each pair meets nearly the same load from "
          "other jobs), ratio full / four columns per pair:\n")
        w("| measure | ratios of the pairs | median |")
        w("|---|---|---|")
        for k, name in ((0, "process wall"), (1, "run loop wall"), (2, "stepping thread's CPU over the loop")):
            if k in med:
                w(f"| {name} | {', '.join(f'{x:.2f}' for x in r(k))} | {med[k]:.2f}× |")
        w("")
        ratio = med.get(1)
        w(f"Goal (issue 14) ≤ 1.05×: **{'met' if ratio <= 1.05 else 'missed'}** by the median ratio of the run loop's wall "
          f"time over the pairs ({ratio:.2f}×; process wall {med.get(0, float('nan')):.2f}×, stepping thread's CPU "
          f"{med.get(2, float('nan')):.2f}×). The best-of-repeats table above takes each variant's best run at another "
          "moment, so its ratio carries the load changes between them.\n")
    else:
        ratio = min(full["wall"] / four["wall"], fs["wall_seconds"] / ss["wall_seconds"])
        w(f"Goal (issue 14) ≤ 1.05×: **{'met' if ratio <= 1.05 else 'missed'}** ({ratio:.2f}×, the better of the two wall ratios).\n")
    pf, p4 = prof.get("full output"), prof.get("4 columns")
    if pf and p4:
        w("Where the difference goes: both runs profiled (`perf record -g`), the samples of each thread and library "
          "in CPU µs per communication step, full output minus four columns:\n")
        keys = sorted({(r[1], r[2]) for r in pf["by_dso"] + p4["by_dso"]})
        us = lambda p, k: sum(r[0] for r in p["by_dso"] if (r[1], r[2]) == k) / PERF_HZ / p["steps"] * 1e6
        w("| thread | library | full output [µs/step] | 4 columns [µs/step] | difference [µs/step] |")
        w("|---|---|---|---|---|")
        tot_f = tot_4 = 0.0
        for k in sorted(keys, key=lambda k: -(us(pf, k) - us(p4, k))):
            a, b = us(pf, k), us(p4, k)
            tot_f, tot_4 = tot_f + a, tot_4 + b
            if abs(a - b) < 0.05 and max(a, b) < 0.5:
                continue
            thread = "stepping (main)" if k[0] == pf["main"] else k[0]
            w(f"| {thread} | {dso_name(k[1])} | {a:.2f} | {b:.2f} | {a - b:+.2f} |")
        w(f"| all | all | {tot_f:.2f} | {tot_4:.2f} | {tot_f - tot_4:+.2f} |")
        w("")
        main = pf["main"]
        diff = lambda pred: sum(us(pf, k) - us(p4, k) for k in keys if pred(k))
        fmu_libs = ("riser_platform.so", "dat_tensioner.so", "libm.so.6")
        d_fmu = diff(lambda k: k[0] == main and k[1] in fmu_libs)
        d_master = diff(lambda k: k[0] == main and k[1] == main)
        d_rest = diff(lambda k: k[0] == main and k[1] not in fmu_libs and k[1] != main)
        d_writer = diff(lambda k: k[0] != main)
        w(f"Per communication step, full output costs the stepping thread {d_fmu + d_master + d_rest:+.2f} µs in these "
          f"profiles: {d_fmu:+.2f} in the FMUs' libraries (with libm), {d_master:+.2f} in the master's code, {d_rest:+.2f} in "
          f"the C library and the kernel; and {d_writer:+.2f} µs on the results writer's thread. run.json's sampled timers "
          f"(the best-wall runs of the table) put the FMU get/set calls at {(gs(fs) - gs(ss)) / n * 1e6:+.2f} µs and the doSteps "
          f"at {(ds(fs) - ds(ss)) / n * 1e6:+.2f} µs per step more. Single profiles of the two runs differ from run to run by "
          "more than these differences when other jobs share the machine; each is the least disturbed of the repeats.\n")
        w("The rows of the FMUs' libraries are time in the FMUs' own code: with full output it answers an fmi2GetReal "
          "(and fmi2GetBoolean) for every recorded variable, about 50 values a step, as the get/set row above shows "
          "too; the master makes one grouped call per FMU and type for them and reads nothing twice (master/tests/observe.rs "
          "counts the calls). The rows of the master's own library on the stepping thread are the observation copy and "
          "the row hand-off; the writer thread's rows (formatting and writing) run on the other core and cost wall time "
          "only when that core is taken by other work. The stepping thread's CPU difference is what bounds the ratio.\n")
        perf_table(w, pf, "Profile, full output")


if __name__ == "__main__":
    main()

#!/usr/bin/env python3
"""Sweep throughput (issue 11), side by side in one run on this machine: the same sweep with one
and with two workers, locally (`cosim sweep --jobs`) and on a Dask LocalCluster (the package
python/riser_cosim); the per-case overhead outside the simulation; cases per core-minute; and the
wall time of a 300-case sweep of the full 88 s scenario.

    target/venv/bin/python tools/study/bench_sweep.py [--cases 40] [--big 300] [--json out.json]

Writes a Markdown section on stdout (tools/study/bench.py puts it into docs/benchmarks.md).

Definitions (per sweep of N cases on W workers, wall time T, each case's own stepping time s_i
from its run.json):
- parallel efficiency = T(1 worker) / (W * T(W workers));
- per-case overhead = (W * T - sum s_i) / N: every second of the workers not spent stepping the
  FMUs (loading, initializing, criteria, writing, process start, scheduling, idle), per case;
- cases per core-minute = N / (W * T / 60).
"""
import argparse
import json
import os
import shutil
import subprocess
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]
COSIM = os.environ.get("COSIM_BIN", str(ROOT / "target" / "release" / "cosim"))
sys.path.insert(0, str(ROOT / "python"))


def sweep_file(d, n):
    """N cases of calm-disconnect from 0 to 32 s, the release time varied."""
    p = Path(d) / "throughput.toml"
    times = ", ".join(f"{28.0 + 0.05 * k:.2f}" for k in range(n))
    p.write_text(f'system = "{ROOT / "examples" / "calm-disconnect.ssd"}"\n[fixed]\nstop = 32.0\n'
                 f'[factors]\n"riser.disconnect.time" = [{times}]\n')
    return p


def big_file(d, n):
    """N cases of waves-2m as shipped (0 ... 88 s, regular waves): heights x periods x phases."""
    heights = [1.0, 1.5, 2.0, 2.5, 3.0, 3.5]
    periods = [6.0, 7.0, 8.0, 9.0, 10.0, 11.0, 12.0, 13.0, 14.0, 15.0]
    phases = [0, 1, 2, 3, 4]
    assert len(heights) * len(periods) * len(phases) == 300
    p = Path(d) / "big.toml"
    p.write_text(f'system = "{ROOT / "examples" / "waves-2m.ssd"}"\n[factors]\n'
                 f'"riser.waves.height" = {heights}\n"riser.waves.period" = {periods}\n"riser.disconnect.phase" = {phases}\n')
    if n != 300:
        raise SystemExit("--big takes 300 (the matrix above)")
    return p


def stepping(out):
    total = 0.0
    for rj in Path(out, "cases").glob("*/run.json"):
        total += json.loads(rj.read_text())["sweep_case"]["stepping_seconds"] or 0.0
    return total


def local(f, out, jobs):
    shutil.rmtree(out, ignore_errors=True)
    t = time.perf_counter()
    r = subprocess.run([COSIM, "sweep", str(f), "--output", str(out), "--jobs", str(jobs), "--quiet"])
    wall = time.perf_counter() - t
    if r.returncode not in (0, 2):
        raise SystemExit(f"cosim sweep exited {r.returncode}")
    sj = json.loads(Path(out, "sweep.json").read_text())
    return {"wall": wall, "stepping": stepping(out), "cases": sj["cases"], "in_case_overhead": sj["mean_overhead_seconds_per_case"]}


def dask(f, out, workers):
    from dask.distributed import Client, LocalCluster
    from riser_cosim.sweep import run
    shutil.rmtree(out, ignore_errors=True)
    import resource

    def cpu():
        r = resource.getrusage(resource.RUSAGE_SELF)
        return r.ru_utime + r.ru_stime

    with LocalCluster(n_workers=workers, threads_per_worker=1, processes=True, dashboard_address=None) as c, Client(c) as client:
        client.run(lambda: None)  # the workers are up before the clock starts
        before = cpu() + sum(client.run(cpu).values())
        t = time.perf_counter()
        code = run(f, out, client=client, cosim=COSIM, quiet=True)
        wall = time.perf_counter() - t
        # the CPU of Dask's own Python processes (this client with its scheduler, the workers;
        # not their cosim child processes)
        dask_cpu = cpu() + sum(client.run(cpu).values()) - before
    if code not in (0, 2):
        raise SystemExit(f"riser_cosim.sweep.run returned {code}")
    sj = json.loads(Path(out, "sweep.json").read_text())
    return {"wall": wall, "stepping": stepping(out), "cases": sj["cases"], "dask_cpu": dask_cpu}


def derived(r, workers):
    return {"overhead_ms": 1e3 * (workers * r["wall"] - r["stepping"]) / r["cases"], "per_core_minute": r["cases"] / (workers * r["wall"] / 60)}


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--cases", type=int, default=40)
    ap.add_argument("--big", type=int, default=300, help="cases of the big sweep (0: skip it)")
    ap.add_argument("--repeat", type=int, default=5, help="times the four runs are repeated")
    ap.add_argument("--json", help="also write the numbers here")
    a = ap.parse_args(argv)
    res = {}
    with tempfile.TemporaryDirectory(prefix="bench-sweep-") as d:
        f = sweep_file(d, a.cases)
        local(f, Path(d, "warm"), 2)  # untimed: the files in the page cache, the FMUs unpacked once
        # interleaved and repeated, so that a change in the machine's load hits all four alike;
        # the fastest of the repeats counts (the least disturbed by the shared machine)
        # the efficiency from pairs run back to back (1 worker, then 2), the median over the
        # repeats: this machine's speed drifts by up to 20 % from one minute to the next
        runs = {"local1": [], "dask1": [], "local2": [], "dask2": []}
        pairs = {"local": [], "dask": []}
        for _ in range(a.repeat):
            l1, l2 = local(f, Path(d, "l1"), 1), local(f, Path(d, "l2"), 2)
            d1, d2 = dask(f, Path(d, "d1"), 1), dask(f, Path(d, "d2"), 2)
            for k, r in (("local1", l1), ("local2", l2), ("dask1", d1), ("dask2", d2)):
                runs[k].append(r)
            pairs["local"].append(l1["wall"] / (2 * l2["wall"]))
            pairs["dask"].append(d1["wall"] / (2 * d2["wall"]))
        for k, v in runs.items():
            res[k] = min(v, key=lambda r: r["wall"])
            res[k]["walls"] = [r["wall"] for r in v]
        res["pairs"] = pairs
        if a.big:
            b = big_file(d, a.big)
            res["big"] = local(b, Path(d, "big"), 2)
    for k, w in [("local1", 1), ("local2", 2), ("dask1", 1), ("dask2", 2)]:
        res[k].update(derived(res[k], w))
    med = lambda v: sorted(v)[len(v) // 2]
    eff_local = med(res["pairs"]["local"])
    eff_dask = med(res["pairs"]["dask"])
    res["efficiency"] = {"local": eff_local, "dask": eff_dask}
    if a.json:
        Path(a.json).write_text(json.dumps(res, indent=1))
    n = a.cases
    L1, L2, D1, D2 = res["local1"], res["local2"], res["dask1"], res["dask2"]
    mean_step = L1["stepping"] / n
    lines = [
        "## Sweeps: throughput, parallel efficiency, per-case overhead",
        "",
        f"`tools/study/bench_sweep.py`: one sweep of {n} cases (calm-disconnect from 0 to 32 s, the release time varied; "
        f"{mean_step:.2f} s of stepping a case), run with one and with two workers, locally (`cosim sweep --jobs`) and on a "
        "Dask LocalCluster of worker processes (`riser_cosim.sweep.run`, one task per case, shared file system), "
        f"{a.repeat} times in one run: each time the 1-worker and then the 2-worker run, back to back. The walls are the fastest of the repeats; "
        "the parallel efficiency is the median over the repeats of the pair's T(1) / (2 T(2)) (this machine's speed drifts by up to 20 % "
        "from one minute to the next, so only back-to-back runs compare). Overhead per case = (workers × wall − Σ stepping) / cases: every worker-second not spent "
        "stepping the FMUs (loading, initializing, criteria, writing, process start, scheduling, idle). "
        "Cases per core-minute = cases / (workers × wall / 60).",
        "",
        "| run | wall [s] | per-case overhead [ms] | cases per core-minute | parallel efficiency (2 against 1 worker, median of the pairs) |",
        "|---|---|---|---|---|",
        f"| local, 1 worker | {L1['wall']:.2f} | {L1['overhead_ms']:.0f} | {L1['per_core_minute']:.0f} | |",
        f"| local, 2 workers | {L2['wall']:.2f} | {L2['overhead_ms']:.0f} | {L2['per_core_minute']:.0f} | {100 * eff_local:.0f} % |",
        f"| Dask, 1 worker | {D1['wall']:.2f} | {D1['overhead_ms']:.0f} | {D1['per_core_minute']:.0f} | |",
        f"| Dask, 2 workers | {D2['wall']:.2f} | {D2['overhead_ms']:.0f} | {D2['per_core_minute']:.0f} | {100 * eff_dask:.0f} % |",
        "",
        f"Each pair's efficiency, local: {', '.join(f'{100 * e:.0f} %' for e in res['pairs']['local'])}; Dask: "
        f"{', '.join(f'{100 * e:.0f} %' for e in res['pairs']['dask'])}. The stepping alone (Σ over the cases, the fastest runs) "
        f"took {L1['stepping']:.2f} s with one local worker and {L2['stepping']:.2f} s with two, {D1['stepping']:.2f} s and "
        f"{D2['stepping']:.2f} s on Dask. Dask's own Python processes (this client with its scheduler, the workers; not their "
        f"`cosim` processes) used {D1['dask_cpu']:.2f} s of CPU in the 1-worker run and {D2['dask_cpu']:.2f} s in the 2-worker "
        f"run ({100 * D2['dask_cpu'] / (2 * D2['wall']):.0f} % of the two cores over its wall time): on this 2-core machine they "
        "share the cores with the two cases, which is what a LocalCluster of two workers loses against one; on a cluster the "
        "client and scheduler run on a machine of their own.",
        "",
        f"Inside a local case (run.json: wall − stepping, the mean over the cases of the 2-worker run): "
        f"{1e3 * (L2['in_case_overhead'] or 0):.1f} ms. Goals: efficiency ≥ 90 %; overhead ≤ 20 ms a case locally and "
        f"≤ 50 ms on Dask.",
    ]
    if "big" in res:
        B = res["big"]
        lines += ["", f"A 300-case sweep of the full 88 s waves-2m scenario (regular waves: 6 heights × 10 periods × 5 release "
                  f"phases), `cosim sweep --jobs 2` on this 2-core machine: **{B['wall']:.0f} s** wall "
                  f"({B['stepping'] / B['cases']:.2f} s of stepping a case; {300 / (2 * B['wall'] / 60):.0f} cases per core-minute)."]
    print("\n".join(lines))


if __name__ == "__main__":
    main()

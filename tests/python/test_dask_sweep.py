"""Sweeps on Dask (issue 11) with the package python/riser_cosim (installed into target/venv by
`cargo xtask test`): the small example sweep on a two-process LocalCluster gives the summary of a
local `cosim sweep`; so does a sweep whose files are uploaded to the workers instead of shared;
a worker killed mid-sweep loses no case and duplicates none; a client that dies mid-sweep is
resumed by running the same command again; a bad sweep file is refused before any task."""
import csv
import json
import os
import signal
import subprocess
import sys
import tempfile
from pathlib import Path

import pytest

from conftest import ROOT

COSIM = os.environ.get("COSIM_BIN", str(ROOT / "target" / "release" / "cosim"))
SMALL = ROOT / "examples" / "sweeps" / "operability-small.toml"

riser_cosim = pytest.importorskip("riser_cosim.sweep", reason="the package python/riser_cosim is not installed (pip install -e python)")
distributed = pytest.importorskip("dask.distributed")


def table(out):
    """summary.csv without the wall time (the one column that differs from run to run)."""
    rows = list(csv.DictReader(open(Path(out) / "summary.csv")))
    for r in rows:
        r.pop("wall_s", None)
    return rows


def release_time_sweep(tmp_path, n=6):
    """A quick sweep (calm water, n release times 0.2 s apart, stopped 4 s after the first): ~0.5 s a case."""
    p = tmp_path / "release-time.toml"
    times = ", ".join(f"{28.0 + 0.2 * k:.1f}" for k in range(n))
    p.write_text(f'system = "{ROOT / "examples" / "calm-disconnect.ssd"}"\n'
                 "[fixed]\nstop = 32.0\n"
                 f'[factors]\n"riser.disconnect.time" = [{times}]\n')
    return p


def local(sweep, out):
    subprocess.run([COSIM, "sweep", str(sweep), "--output", str(out), "--quiet"], check=True, timeout=900)
    return table(out)


@pytest.fixture(scope="module")
def cluster():
    from dask.distributed import Client, LocalCluster
    c = LocalCluster(n_workers=2, threads_per_worker=1, processes=True, dashboard_address=None)
    client = Client(c)
    yield client
    client.close()
    c.close()


def test_the_package_is_installed_from_the_repository():
    assert Path(riser_cosim.__file__).resolve().is_relative_to(ROOT / "python"), riser_cosim.__file__
    cli = Path(sys.executable).parent / "riser-cosim-sweep"
    r = subprocess.run([str(cli), "--help"], capture_output=True, text=True, timeout=60)
    assert r.returncode == 0 and "--scheduler" in r.stdout and "--upload" in r.stdout, r.stderr


def test_small_example_on_a_local_cluster_equals_the_local_sweep(tmp_path, cluster):
    out = tmp_path / "dask"
    code = riser_cosim.run(SMALL, out, client=cluster, cosim=COSIM, quiet=True)
    assert code == 0
    sj = json.loads((out / "sweep.json").read_text())
    assert sj["cases"] == 12 and sj["completed"] == 12 and sj["run_now"] == 0, sj
    want = local(SMALL, tmp_path / "local")
    assert table(out) == want
    for f in ["summary.parquet", "operability.png", "envelope.png", "operability.csv"]:
        assert (out / f).is_file(), f
    # the same command again runs nothing
    assert riser_cosim.run(SMALL, out, client=cluster, cosim=COSIM, quiet=True) == 0
    assert json.loads((out / "sweep.json").read_text())["run_now"] == 0


def test_uploaded_files_give_the_summary_of_a_shared_file_system(tmp_path, cluster):
    # the workers get the sweep, system and FMU files and cosim from the client, run each case in
    # their own temporary folder, and send the case back
    f = release_time_sweep(tmp_path)
    out = tmp_path / "uploaded"
    assert riser_cosim.run(f, out, client=cluster, cosim=COSIM, upload=True, quiet=True) == 0
    assert table(out) == local(f, tmp_path / "local")
    sj = json.loads((out / "sweep.json").read_text())
    assert sj["run_now"] == 0 and sj["completed"] == 6, sj
    # nothing of the sweep is left in the workers' temporary folder
    left = cluster.run(lambda: [str(p) for p in Path(tempfile.gettempdir()).glob("riser-cosim-bundle-*")])
    assert not any(left.values()), left


def test_a_killed_worker_loses_no_case_and_duplicates_none(tmp_path):
    from dask.distributed import Client, LocalCluster
    f = release_time_sweep(tmp_path, n=10)
    out = tmp_path / "killed"
    killed = []

    def kill_one(case, client):
        if not killed:
            pids = client.run(os.getpid)
            addr, pid = sorted(pids.items())[0]
            killed.append(pid)
            os.kill(pid, signal.SIGKILL)

    with LocalCluster(n_workers=2, threads_per_worker=1, processes=True, dashboard_address=None) as c, Client(c) as client:
        code = riser_cosim.run(f, out, client=client, cosim=COSIM, quiet=True, on_result=kill_one)
    assert killed, "no worker was killed"
    assert code == 0
    rows = table(out)
    assert [r["case"] for r in rows] == [f"{k:04d}" for k in range(1, 11)]
    assert rows == local(f, tmp_path / "local")


def test_a_dead_client_is_resumed_by_the_same_command(tmp_path, cluster):
    f = release_time_sweep(tmp_path, n=8)
    out = tmp_path / "resumed"
    arrived = []

    def die(case, client):
        arrived.append(case)
        if len(arrived) == 3:
            raise KeyboardInterrupt

    assert riser_cosim.run(f, out, client=cluster, cosim=COSIM, quiet=True, on_result=die) == 130
    kept = [p.name for p in (out / "cases").iterdir() if (p / "run.json").is_file()]
    assert len(kept) >= 3
    assert riser_cosim.run(f, out, client=cluster, cosim=COSIM, quiet=True) == 0
    sj = json.loads((out / "sweep.json").read_text())
    assert sj["completed"] == 8 and sj["run_now"] == 0, sj
    assert table(out) == local(f, tmp_path / "local")


def test_a_bad_sweep_file_is_refused_before_any_task(tmp_path):
    bad = tmp_path / "bad.toml"
    bad.write_text(f'system = "{ROOT / "examples" / "calm-disconnect.ssd"}"\n[factors]\n"riser.waves.hieght" = [1.0]\n')
    cli = Path(sys.executable).parent / "riser-cosim-sweep"
    r = subprocess.run([str(cli), str(bad), "--output", str(tmp_path / "o"), "--cosim", COSIM],
                       capture_output=True, text=True, timeout=120)
    assert r.returncode == 1 and "hieght" in r.stderr and "did you mean 'riser.waves.height'" in r.stderr, r.stderr
    assert not (tmp_path / "o").exists()

"""Run a `cosim sweep` on a Dask cluster: one task per case.

    riser-cosim-sweep SWEEP.toml --output DIR [--scheduler tcp://host:8786] [--upload]
                      [--cosim PATH] [--local-workers 2] [--keep results] [--retry-failed]

Each task runs the case on a worker with the same case runner `cosim sweep` uses locally: one
`cosim sweep SWEEP --serve` process per worker thread, kept between tasks, runs the cases it is
given by index (the FMUs unpacked and loaded once per worker, as in a local sweep); if it dies,
the case runs in a process of its own (`cosim sweep SWEEP --shard K/N`, K the case's index, N the
number of cases). A case is computed by one implementation wherever it runs. The client skips the cases that DIR
already holds complete (the same content hash), writes each case's record as it arrives, and at
the end runs `cosim sweep SWEEP --output DIR` here, which finds every case done and writes
summary.csv, summary.parquet, the operability diagrams and sweep.json: the summary is that of a
local `cosim sweep` of the same file.

How the FMUs and `cosim` reach the workers:

- shared (the default): the workers see the sweep file, its system file, the FMUs, `cosim` and
  DIR at the same paths as this machine (a shared file system). Each case writes DIR/cases/<id>/
  on the worker.
- `--upload`: this client packs every file a case reads (`cosim sweep --files`) and the `cosim`
  binary into one archive, sends it to each worker once (Dask scatter), and each worker unpacks
  it once into its temporary folder (under a name made from the archive's SHA-256). A case runs
  there and its folder comes back to the client, which writes it into DIR/cases/<id>/.

Fault tolerance: a case is a Dask task; when a worker dies, Dask runs its cases again on another
worker (a case that a dead worker's `cosim` finished anyway is written once: run.json is replaced
atomically, and the summary has one row per case). The client writes results as they arrive, so
after a dead client the same command runs only the cases still missing.
"""
import argparse
import hashlib
import io
import json
import os
import shutil
import subprocess
import sys
import tarfile
import tempfile
import threading
from pathlib import Path

EXIT_ERROR = 1


def _cosim_path(cosim):
    """An absolute path for a given path, the name as given for a command on PATH."""
    return str(Path(cosim).resolve()) if os.sep in cosim else (shutil.which(cosim) or cosim)


def list_cases(cosim, sweep, output, retry_failed=False):
    """The cases of a sweep file as `cosim sweep --list` gives them: [(id, done)], `done` when
    `output` already holds the case complete (cosim decides, by the case's content hash). Raises
    SweepFileError with cosim's message for a bad sweep file."""
    cmd = [cosim, "sweep", sweep, "--list", "--output", output] + (["--retry-failed"] if retry_failed else [])
    r = subprocess.run(cmd, capture_output=True, text=True)
    if r.returncode != 0:
        raise SweepFileError(r.stderr.strip() or f"cosim sweep --list exited {r.returncode}", r.returncode)
    import csv
    rows = list(csv.DictReader(io.StringIO(r.stdout)))
    return [(row["case"], row["done"] == "true") for row in rows]


class SweepFileError(Exception):
    def __init__(self, message, code=EXIT_ERROR):
        super().__init__(message)
        self.code = code


def _bundle(cosim, sweep):
    """The archive of every file a case reads, and the cosim binary: (bytes, sha256, the sweep
    file's path inside it)."""
    r = subprocess.run([cosim, "sweep", sweep, "--files"], capture_output=True, text=True)
    if r.returncode != 0:
        raise SweepFileError(r.stderr.strip(), r.returncode)
    files = [Path(p) for p in r.stdout.splitlines() if p.strip()]
    root = Path(os.path.commonpath([str(p.parent) for p in files]))
    buf = io.BytesIO()
    with tarfile.open(fileobj=buf, mode="w:gz") as tar:
        for p in files:
            info = tar.gettarinfo(str(p), arcname="files/" + str(p.relative_to(root)))
            info.mtime, info.uid, info.gid, info.uname, info.gname = 0, 0, 0, "", ""
            with open(p, "rb") as fh:
                tar.addfile(info, fh)
        info = tar.gettarinfo(cosim, arcname="bin/cosim")
        info.mtime, info.uid, info.gid, info.uname, info.gname = 0, 0, 0, "", ""
        with open(cosim, "rb") as fh:
            tar.addfile(info, fh)
    data = buf.getvalue()
    return data, hashlib.sha256(data).hexdigest(), "files/" + str(Path(sweep).resolve().relative_to(root))


def _unpacked(data, digest):
    """On a worker: the folder where the bundle with this SHA-256 is unpacked (once per worker
    machine; a second task waits for the first to finish unpacking)."""
    home = Path(tempfile.gettempdir()) / f"riser-cosim-bundle-{digest[:16]}"
    done = home / ".complete"
    if done.exists():
        return home
    if hashlib.sha256(data).hexdigest() != digest:
        raise RuntimeError("the sweep bundle arrived damaged (SHA-256 differs)")
    part = Path(tempfile.mkdtemp(prefix=f"riser-cosim-bundle-{digest[:16]}-part-"))
    with tarfile.open(fileobj=io.BytesIO(data), mode="r:gz") as tar:
        if hasattr(tarfile, "data_filter"):
            tar.extractall(part, filter="data")
        else:  # Python before 3.11.4/3.12: the same checks by hand (regular files inside `part`)
            for m in tar.getmembers():
                if not m.isfile() or m.name.startswith("/") or ".." in Path(m.name).parts:
                    raise RuntimeError(f"the sweep bundle holds an unexpected entry: {m.name}")
            tar.extractall(part)
    (part / ".complete").write_text(digest)
    try:
        os.rename(part, home)
    except OSError:
        # another task of this machine was first: use its folder
        shutil.rmtree(part, ignore_errors=True)
    return home


def _remove_bundle(digest):
    """On a worker, at the end of a sweep: ends its serving processes of the bundle and removes
    the unpacked bundle (and any half-unpacked copy), so that nothing of the sweep is left in the
    worker's temporary folder."""
    _stop_servers(f"riser-cosim-bundle-{digest[:16]}")
    tmp = Path(tempfile.gettempdir())
    for p in tmp.glob(f"riser-cosim-bundle-{digest[:16]}*"):
        shutil.rmtree(p, ignore_errors=True)


# On a worker: one `cosim sweep --serve` process per (worker thread, command), kept between tasks,
# so that the process start and the loading of the FMUs are paid once per worker, not per case.
_servers = {}
_servers_lock = threading.Lock()


def _served(cmd, index):
    """Runs case `index` through this worker thread's `cosim sweep --serve` process for `cmd`
    (started on first use, started again if it died). Returns its reply, or None when the
    process fails (the caller then runs the case in a process of its own)."""
    key = (threading.get_ident(), tuple(cmd))
    with _servers_lock:
        p = _servers.get(key)
    for attempt in range(2):
        if p is None or p.poll() is not None:
            p = subprocess.Popen(cmd + ["--serve"], stdin=subprocess.PIPE, stdout=subprocess.PIPE, stderr=subprocess.DEVNULL,
                                 text=True, bufsize=1)
            with _servers_lock:
                _servers[key] = p
        try:
            p.stdin.write(f"{index}\n")
            p.stdin.flush()
            line = p.stdout.readline()
            if line:
                return json.loads(line)
        except (OSError, ValueError):
            pass
        p.kill()
        p = None
    return None


def _case_cmd(cosim, sweep, output, keep_results, retry_failed):
    cmd = [cosim, "sweep", sweep, "--output", output, "--jobs", "1", "--quiet"]
    if keep_results:
        cmd += ["--keep", "results"]
    if retry_failed:
        cmd.append("--retry-failed")
    return cmd


def _run_one(cmd, index, n):
    """The case `index` of `n`: through the worker's serving process, else in a process of its
    own (`--shard index/n`). Returns (exit code, message)."""
    reply = _served(cmd, index)
    if reply is not None:
        return reply["code"], reply.get("message") or ""
    r = subprocess.run(cmd + ["--shard", f"{index}/{n}"], capture_output=True, text=True)
    return r.returncode, "\n".join(r.stderr.strip().splitlines()[-5:])


def _stop_servers(containing=""):
    """Ends this worker's serving processes (those whose command mentions `containing`)."""
    with _servers_lock:
        keys = [k for k in _servers if any(containing in a for a in k[1])]
        procs = [_servers.pop(k) for k in keys]
    for p in procs:
        try:
            p.stdin.close()
            p.wait(timeout=30)
        except Exception:
            p.kill()


def run_case(cosim, sweep, output, index, n, case, keep_results=False, retry_failed=False):
    """One Dask task, on a worker with a shared file system: the case `index` of `n` into
    DIR/cases/<case>/. Returns (case, exit code, message, None)."""
    code, message = _run_one(_case_cmd(cosim, sweep, output, keep_results, retry_failed), index, n)
    return case, code, message, None


def run_case_uploaded(data, digest, sweep_rel, index, n, case, keep_results=False):
    """One Dask task, on a worker without the client's file system: unpacks the bundle (once),
    runs the case into a folder of its own, and returns its files: (case, exit code, stderr
    tail, {name: bytes})."""
    home = _unpacked(data, digest)
    # one output folder per worker thread (its serving process writes there); each case's folder
    # is sent back and removed, so a case always runs afresh here
    out = home / f"out-{os.getpid()}-{threading.get_ident()}"
    d = out / "cases" / case
    shutil.rmtree(d, ignore_errors=True)
    cmd = _case_cmd(str(home / "bin" / "cosim"), str(home / sweep_rel), str(out), keep_results, False)
    code, message = _run_one(cmd, index, n)
    files = {}
    if d.is_dir():
        for p in sorted(d.iterdir()):
            if p.is_file():
                files[p.name] = p.read_bytes()
    shutil.rmtree(d, ignore_errors=True)
    return case, code, message, files


def _write_case(output, case, files):
    """Writes a case's files that came back from a worker into DIR/cases/<case>/, run.json last
    and each by rename, so that a half-written case is never taken as done."""
    d = Path(output) / "cases" / case
    d.mkdir(parents=True, exist_ok=True)
    for name in sorted(files, key=lambda k: k == "run.json"):
        if "/" in name or "\\" in name or name in ("", ".", ".."):
            continue
        tmp = d / f".{name}.{os.getpid()}.tmp"
        tmp.write_bytes(files[name])
        os.replace(tmp, d / name)


def run(sweep, output, *, client=None, scheduler=None, local_workers=2, cosim="cosim", upload=False, keep_results=False,
        retry_failed=False, quiet=False, on_result=None):
    """Runs the sweep file on Dask into `output` and returns `cosim sweep`'s exit code for the
    collecting run here (0 every case ok, 2 some not ok, 1 a bad file or a case that could not
    be run, 130/143 interrupted). `client`: a dask.distributed Client to use; else one for
    `scheduler`, else a LocalCluster of `local_workers` processes. `on_result(case, client)` is
    called as each case arrives (tests use it to kill a worker mid-sweep)."""
    from dask.distributed import Client, LocalCluster, as_completed

    cosim = _cosim_path(cosim)
    sweep = str(Path(sweep).resolve())
    output = str(Path(output).resolve())
    say = (lambda *a: None) if quiet else (lambda *a: print("riser-cosim-sweep:", *a, file=sys.stderr, flush=True))
    try:
        cases = list_cases(cosim, sweep, output, retry_failed)
    except SweepFileError as e:
        print(e, file=sys.stderr)
        return e.code
    todo = [(k, c) for k, (c, done) in enumerate(cases) if not done]
    n = len(cases)
    own_cluster = own_client = None
    if client is None:
        if scheduler:
            client = own_client = Client(scheduler)
        else:
            own_cluster = LocalCluster(n_workers=local_workers, threads_per_worker=1, processes=True, dashboard_address=None)
            client = own_client = Client(own_cluster)
    failed = []
    digest = None
    try:
        threads = sum(w["nthreads"] for w in client.scheduler_info()["workers"].values()) or 1
        say(f"{n} cases, {n - len(todo)} done before, {len(todo)} to run on {threads} worker threads "
            f"({'uploaded' if upload else 'shared file system'}; {client.scheduler.address})")
        if todo:
            Path(output, "cases").mkdir(parents=True, exist_ok=True)
            if upload:
                data, digest, sweep_rel = _bundle(cosim, sweep)
                say(f"bundle of {len(data) / 1e6:.1f} MB (SHA-256 {digest[:12]}) sent to every worker")
                [bundle] = client.scatter([data], broadcast=True)
                futures = [client.submit(run_case_uploaded, bundle, digest, sweep_rel, k, n, c, keep_results, key=f"case-{c}-{digest[:8]}",
                                         pure=False) for k, c in todo]
            else:
                futures = [client.submit(run_case, cosim, sweep, output, k, n, c, keep_results, retry_failed, pure=False) for k, c in todo]
            for fut in as_completed(futures):
                try:
                    case, code, tail, files = fut.result()
                except Exception as e:  # the task itself failed (e.g. its worker died too often)
                    failed.append(str(e))
                    say(f"a task failed: {e}")
                    continue
                if files:
                    _write_case(output, case, files)
                # 2: the case ran and is recorded as not ok; anything else: it could not be run
                if code not in (0, 2):
                    failed.append(case)
                    say(f"case {case}: cosim exited {code}:\n{tail}")
                if on_result is not None:
                    on_result(case, client)
    except KeyboardInterrupt:
        say("interrupted: the cases that arrived are recorded; run the same command again to finish the rest")
        return 130
    finally:
        if todo and digest is None:
            try:
                client.run(_stop_servers, sweep)
            except Exception as e:  # a worker gone: its serving processes end with it
                say(f"could not stop the serving processes on every worker: {e}")
        if digest is not None:
            try:
                client.run(_remove_bundle, digest)
            except Exception as e:  # a worker gone: its machine's temporary folder keeps a copy
                say(f"could not remove the unpacked files on every worker: {e}")
        if own_client is not None:
            own_client.close()
        if own_cluster is not None:
            own_cluster.close()
    cmd = [cosim, "sweep", sweep, "--output", output, "--jobs", "1"]
    if quiet:
        cmd.append("--quiet")
    if keep_results:
        cmd += ["--keep", "results"]
    final = subprocess.run(cmd)
    if failed and final.returncode == 0:
        return EXIT_ERROR
    return final.returncode


def main(argv=None):
    ap = argparse.ArgumentParser(prog="riser-cosim-sweep", description=__doc__.split("\n\n")[0])
    ap.add_argument("sweep", help="the sweep file (TOML)")
    ap.add_argument("--output", "-o", required=True, help="the sweep folder (on this machine; with a shared file system, seen "
                    "by every worker at the same path)")
    ap.add_argument("--scheduler", help="address of a running Dask scheduler, e.g. tcp://host:8786 (default: a LocalCluster here)")
    ap.add_argument("--local-workers", type=int, default=2, help="LocalCluster worker processes (without --scheduler)")
    ap.add_argument("--upload", action="store_true", help="send the FMUs, the system and sweep files and cosim to the workers "
                    "instead of relying on a shared file system")
    ap.add_argument("--cosim", default=os.environ.get("COSIM_BIN", "cosim"), help="the cosim binary (with a shared file system: "
                    "the same path on every worker)")
    ap.add_argument("--keep", choices=["results"], help="keep each case's time series (results.parquet)")
    ap.add_argument("--retry-failed", action="store_true", help="run the cases recorded as failed again")
    ap.add_argument("--quiet", action="store_true")
    a = ap.parse_args(argv)
    return run(a.sweep, a.output, scheduler=a.scheduler, local_workers=a.local_workers, cosim=a.cosim, upload=a.upload,
               keep_results=a.keep == "results", retry_failed=a.retry_failed, quiet=a.quiet)


if __name__ == "__main__":
    sys.exit(main())

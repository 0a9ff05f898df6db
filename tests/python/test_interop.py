"""The shipped scenario archives in other co-simulation tools (issue 8, deliverables 5 and 7):
libcosim (libcosimpy), ecos (ecospy), FMPy's SSP simulator and OMSimulator run
target/ssp/calm-disconnect.ssp, waves-2m.ssp and waves-3.5m.ssp as shipped, and their results are compared with
`cosim run --scheme jacobi` at the same 1 ms step: tensioner.piston.stroke, tensioner.hpv.p and
riser.winch.tension within 1e-6 of the largest magnitude cosim reaches over the span (a pointwise
relative error is meaningless where the stroke crosses zero), and the same number of end-stop
contacts in both FMUs. Each FMU alone in libcosim, ecos and OMSimulator gives FMPy's simulate_fmu
numbers (the steps docs/interop.md gives).

All four tools step with a fixed step and exchange the values after every FMU has stepped, which is
cosim's Jacobi scheme. Each tool's own faults are stated where they bite (docs/interop.md): a tool that
cannot start the scenario, or whose answer differs for a reason of its own, is an xfail naming the
measured difference and the fault; a tool that is not installed is a skip naming what is missing
(OMSimulator is not in CI: it has no usable wheel and is built from source, docs/interop.md; set
OMSIMULATOR_PYTHON_PATH to run its tests). The runners and the measure are in peers.py, which
`cargo xtask interop` uses for all six scenarios.
"""
import os
import sys

import pytest

from conftest import ROOT, fmu_path

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import peers  # noqa: E402
from peers import STEP, compare, verdict  # noqa: E402

COSIM = os.environ.get("COSIM_BIN", str(ROOT / "target" / "release" / "cosim"))
SSP_DIR = ROOT / "target" / "ssp"
# waves-3.5m: 56 end-stop hits, which carry any last-bit difference into the result; it differed
# by 1e-3 in the tools that add their steps up until the FMUs took the communication point to 1 ns
SCENARIOS = ["calm-disconnect", "waves-2m", "waves-3.5m"]


def ssp(name):
    p = SSP_DIR / f"{name}.ssp"
    if not p.exists():
        pytest.fail(f"{p} does not exist: run `cargo xtask fmu` first")
    return str(p)


def default_experiment(name):
    return peers.default_experiment(ssp(name))


def available(peer):
    """Calls the peer's loader; a peer that is not installed is a skip with the reason."""
    try:
        return peer()
    except peers.Missing as e:
        pytest.skip(str(e))


_reference = {}


def cosim_reference(name, start, tmp_dir):
    key = (name, start)
    if key not in _reference:
        _reference[key] = peers.cosim_reference(COSIM, ssp(name), start, tmp_dir / f"cosim-{name}-{start:g}")
    return _reference[key]


@pytest.fixture(scope="module")
def tmp_dir(tmp_path_factory):
    return tmp_path_factory.mktemp("interop")


def assert_matches(diff, counts):
    assert peers.matches(diff, counts), verdict(diff, counts)


def assert_bit_identical(diff, counts):
    """The FMUs evaluate the communication point and step on a 1 ns grid (fmi2::export::grid_time and
    grid_step), so a tool that steps as cosim's Jacobi scheme does gives its numbers to the bit,
    whatever its clock; this fails when that grid is lost."""
    assert_matches(diff, counts)
    assert all(r == 0 for r, _ in diff.values()), "not bit-identical: " + verdict(diff, counts)


# --- libcosim (Open Simulation Platform) -------------------------------------------------------------------

@pytest.mark.parametrize("name", SCENARIOS)
def test_libcosim_runs_the_scenario_as_cosim_does(name, tmp_dir):
    available(peers.libcosim)
    path = ssp(name)
    # libcosim's own fault: from_ssp_file without a step size and without the OSP annotation that
    # gives one crashes the process (segmentation fault). The shipped files carry the annotation,
    # so the file is loaded as a user would, without a step size; it must be cosim's step.
    assert peers.osp_step(path) == peers.cosim_step(path) == STEP, f"{path}: the com.opensimulationplatform FixedStepAlgorithm step is not cosim's"
    start, stop = default_experiment(name)
    peer, t0 = peers.run_libcosim(path, stop)
    assert t0 == start, f"libcosim started at {t0} s, the file's DefaultExperiment says {start} s"
    diff, counts = compare(cosim_reference(name, start, tmp_dir), start, peer)
    assert_bit_identical(diff, counts)


# --- ecos (ecospy) -----------------------------------------------------------------------------------------

@pytest.mark.parametrize("name", SCENARIOS)
def test_ecos_runs_the_scenario_from_its_start_time(name, tmp_dir):
    """ecos from the file's start time (0 s: ecos refuses a negative one, which the scenarios had
    until issue 8), with the one parameter-set name ecos applies, which the shipped files give both
    components."""
    available(peers.ecos)
    start, stop = default_experiment(name)
    peer, error = peers.run_ecos(ssp(name), name, start, stop)
    assert peer is not None, f"ecos refused to start at {start:g} s: {error}"
    diff, counts = compare(cosim_reference(name, start, tmp_dir), start, peer)
    assert_bit_identical(diff, counts)


# --- FMPy's SSP simulator ----------------------------------------------------------------------------------

@pytest.mark.parametrize("name", SCENARIOS)
def test_fmpy_ssp_runs_the_scenario(name, tmp_dir):
    fmpy = available(peers.fmpy)
    path = ssp(name)
    start, stop = default_experiment(name)
    ref = cosim_reference(name, start, tmp_dir)
    diff, counts = compare(ref, start, peers.run_fmpy_ssp(path, start, stop))
    assert all(a == b for a, b in counts.values()), verdict(diff, counts)
    if any(r > peers.TOL for r, _ in diff.values()):
        # FMPy's fault: simulate_ssp sets every connector to 0.0 and steps without an initial exchange,
        # so the first step sees rod.force = 0 and winch.payout_rate = 0 instead of the static state.
        # Shown, not assumed: the next test adds that exchange alone and gets cosim's answer to the bit.
        pytest.xfail(f"FMPy {fmpy.__version__} simulate_ssp differs by {verdict(diff, counts)}: it starts every "
                     f"connector at 0.0 and does no initial exchange, so the first step sees rod.force = 0 "
                     f"(with the exchange added to its loop it gives cosim's answer bit for bit: "
                     f"test_fmpy_ssp_through_riser_cosim_gives_cosims_answer)")
    assert_matches(diff, counts)


@pytest.mark.parametrize("name", SCENARIOS)
def test_fmpy_ssp_through_riser_cosim_gives_cosims_answer(name, tmp_dir):
    """The user's way round FMPy's two faults (docs/interop.md): riser_cosim.fmpy_ssp.simulate_ssp with
    the start, stop and step from the file gives cosim's numbers bit for bit, labelled as cosim's rows."""
    available(peers.fmpy)
    from riser_cosim.fmpy_ssp import simulate_ssp
    start, stop = default_experiment(name)
    r = simulate_ssp(ssp(name))
    assert r["time"][0] == pytest.approx(start + STEP) and r["time"][-1] == pytest.approx(stop)
    peer = {c: r[c].astype(float) for c in ["time"] + peers.REAL + peers.COUNTS}
    diff, counts = compare(cosim_reference(name, start, tmp_dir), start, peer)
    assert_bit_identical(diff, counts)


# --- OMSimulator (built from source; not in CI) ------------------------------------------------------------

@pytest.mark.parametrize("name", SCENARIOS)
def test_omsimulator_runs_the_scenario_as_cosim_does(name, tmp_dir):
    """The archive as shipped through OMSimulator's importer (oms_importFile): the model name, the
    master (the system's org.openmodelica annotation), start, stop and step all from the file, and the
    file validated against the SSP schema: OMSimulator says nothing worse than info (a schema it cannot
    find, or a file that breaks it, is a warning there, and validation is then skipped or failed)."""
    available(peers.omsimulator)
    path = ssp(name)
    assert peers.oms_step(path) == peers.cosim_step(path) == STEP, f"{path}: OMSimulator's FixedStepMaster step is not cosim's"
    start, stop = default_experiment(name)
    peer, details = peers.run_omsimulator(path, tmp_dir / "oms")
    assert (details["start"], details["stop"], details["step"]) == (start, stop, STEP), details
    assert details["model"] == peers.model_name(path)
    assert not details["warnings"] and not details["errors"], details
    diff, counts = compare(cosim_reference(name, start, tmp_dir), start, peer)
    assert_matches(diff, counts)


# --- each FMU alone (the steps of docs/interop.md) ----------------------------------------------------------

def assert_same_as_fmpy(fmu, peer):
    # not to the bit: the tools' communication points differ in the last bits (libcosim counts
    # nanoseconds, ecos and OMSimulator add the steps up), and the velocity's end-stop contact amplifies that
    d, c = peers.alone_difference(fmu, peers.alone_fmpy(fmu, fmu_path(fmu)), peer)
    assert d <= peers.ALONE_TOL, f"{c}: {d:.2e} of its largest magnitude"


@pytest.mark.parametrize("fmu", peers.ALONE)
def test_fmu_alone_in_libcosim_gives_fmpys_numbers(fmu):
    available(peers.libcosim)
    assert_same_as_fmpy(fmu, peers.alone_libcosim(fmu, fmu_path(fmu)))


@pytest.mark.parametrize("fmu", peers.ALONE)
def test_fmu_alone_in_ecos_gives_fmpys_numbers(fmu):
    available(peers.ecos)
    assert_same_as_fmpy(fmu, peers.alone_ecos(fmu, fmu_path(fmu)))


@pytest.mark.parametrize("fmu", peers.ALONE)
def test_fmu_alone_in_omsimulator_gives_fmpys_numbers(fmu, tmp_dir):
    available(peers.omsimulator)
    assert_same_as_fmpy(fmu, peers.alone_omsimulator(fmu, fmu_path(fmu), tmp_dir / "oms"))
    oms = peers.omsimulator()
    assert not oms.errors(), oms.errors()

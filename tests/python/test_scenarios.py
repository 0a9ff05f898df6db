"""The paper's scenarios (docs/model.md §5.1) run by `cosim` and the behaviours of docs/model.md §5.2 items 1-3
asserted on the results (issue 4, item 7).

Each scenario runs once per session over the full [0, 88] s at the examples' default scheme and step.
"Contacts": the cap-end limit is one physical stop seen from both sides. tensioner.endstop.contacts
counts the piston's episodes at both of its stops (cap and gland end); riser.endstop.contacts counts the
cap-end episodes as the riser sees them (the piston on its stop, or the ring on the closed cylinder
with a slack rod). Both end an episode once the parts are more than 1 mm apart.
"""
import os
import subprocess

import numpy as np
import pytest

from conftest import ROOT, fmu_path

COSIM = os.environ.get("COSIM_BIN", str(ROOT / "target" / "release" / "cosim"))
T_DISCONNECT = 28.0
T0_GAS = 293.15


@pytest.fixture(scope="session")
def results(tmp_path_factory):
    cache = {}

    def get(name):
        if name not in cache:
            out = tmp_path_factory.mktemp(name)
            subprocess.run([COSIM, "run", str(ROOT / "examples" / f"{name}.ssd"), "--output", str(out), "--quiet"],
                           check=True, cwd=ROOT)
            d = np.genfromtxt(out / "results.csv", delimiter=",", names=True, deletechars="")
            cache[name] = d
        return cache[name]

    return get


def fmu_value(name, variable, start_time=0.0):
    """A (calculated) parameter or start value of a built FMU, as FMPy reads it after initialization
    with its default parameters (the calm reference case)."""
    import shutil
    from fmpy import read_model_description, extract
    from fmpy.fmi2 import FMU2Slave
    path = fmu_path(name)
    md = read_model_description(path)
    unzipped = extract(path)
    vr = {v.name: v.valueReference for v in md.modelVariables}[variable]
    s = FMU2Slave(guid=md.guid, unzipDirectory=unzipped, modelIdentifier=md.coSimulation.modelIdentifier, instanceName="x")
    try:
        s.instantiate()
        s.setupExperiment(startTime=start_time)
        s.enterInitializationMode()
        s.exitInitializationMode()
        return s.getReal([vr])[0]
    finally:
        s.terminate()
        s.freeInstance()
        shutil.rmtree(unzipped, ignore_errors=True)


def split(d):
    i = np.searchsorted(d["time"], T_DISCONNECT)
    return i


def contacts(d, i):
    """Contact episodes before and after the disconnect: both sides while connected (any contact then is
    a fault); after it the cylinder's hits at its cap-end stop."""
    both = d["tensioner.endstop.contacts"] + d["riser.endstop.contacts"]
    cyl = d["tensioner.endstop.contacts"]
    return both[i] - both[0], cyl[-1] - cyl[i]


def test_cap_end_limit_is_one_stop_in_the_hang_off(results):
    """Regression (issue 10, "the two end stops disagree"): the ring-side stop sat at the stretched
    closed length, so it engaged before the piston reached its own cap-end stop; the hung-off stack
    rested on the ring stop (68 kN) with the rod carrying 357 kN instead of the stack weight, and the
    two sides counted 14 and 2 contacts. Now, at rest after the hang-off (the last 10 s of
    calm-disconnect):
    * the rod carries the stack's submerged weight to within the seal's Coulomb friction;
    * the ring-side stop carries nothing;
    * the piston is in equilibrium on its cap-end stop: stop force + rod force + piston weight equals
      the hydraulic force pulling it in, to within the friction;
    * both sides count the same cap-end episodes after the release, but for the last rebound when it
      lifts the piston to within micrometres of the 1 mm gap that ends an episode: the riser sees the
      stroke through the payout it integrates from the piston velocity once per step, the tensioner
      its own stroke, so one of them may count that rebound and the other not."""
    d = results("calm-disconnect")
    i = split(d)
    late = d["time"] > 78.0
    w_sub = fmu_value("riser_platform", "riser.stack_submerged_weight")
    friction = fmu_value("dat_tensioner", "friction.coulomb")
    piston_weight = fmu_value("dat_tensioner", "piston.mass") * fmu_value("dat_tensioner", "env.g")
    rod = d["riser.winch.tension"][late]
    assert abs(rod.mean() - w_sub) < friction, (rod.mean(), w_sub)
    assert np.all(d["riser.endstop.force"][late] == 0.0)
    stop = d["tensioner.endstop.force"][late]
    balance = stop + rod + piston_weight - d["tensioner.cylinder.force"][late]
    assert stop.min() > 0.0 and np.max(np.abs(balance)) < friction, (stop.min(), np.max(np.abs(balance)))
    riser_side = d["riser.endstop.contacts"][-1] - d["riser.endstop.contacts"][i]
    cylinder_side = d["tensioner.endstop.contacts"][-1] - d["tensioner.endstop.contacts"][i]
    assert abs(riser_side - cylinder_side) <= 1 and min(riser_side, cylinder_side) >= 3, (riser_side, cylinder_side)


def test_calm_disconnect(results):
    """docs/model.md §5.2-1 (paper Figs. 6, 7)."""
    d = results("calm-disconnect")
    i = split(d)
    before, after = contacts(d, i)
    assert before == 0
    assert after + (d["riser.endstop.contacts"][-1] - d["riser.endstop.contacts"][i]) >= 3, "several end-stop hits"
    assert after >= 1, "the piston reaches the cap-end stop"
    y = d["tensioner.piston.stroke"]
    assert y[i - 1] == pytest.approx(1.5, abs=1e-3) and y[-1] < 0.05, "retracts and comes to rest on the cap-end stop"
    assert np.max(np.abs(d["tensioner.piston.velocity"][-1000:])) < 1e-3
    assert d["tensioner.hpv.p"][-1] < d["tensioner.hpv.p"][0], "p_H falls"
    assert d["tensioner.lpv.p"][-1] > d["tensioner.lpv.p"][0], "p_L rises"
    tl, th = d["tensioner.lpv.T"], d["tensioner.hpv.T"]
    k = np.argmax(tl)
    assert tl[k] > T0_GAS + 10 and tl[-1] < tl[k] - 0.5 * (tl[k] - T0_GAS), "T_L rises, then decays towards 20 C"
    m = np.argmin(th)
    assert th[m] < T0_GAS - 0.5 and th[-1] > th[m], "T_H falls, then climbs back"
    top = d["riser.riser.top_tension"]
    assert top[i:].min() < 0, "the riser top goes into compression at the first hit"
    assert 0 < top[-1] < top[i - 1], "settles at a tension below the connected value"
    az = d["riser.platform.accel_z"]
    assert np.max(np.abs(az[i:])) > 10 * max(np.max(np.abs(az[:i])), 1e-3), "hits show as spikes in platform motion"
    assert d["riser.lmrp.z"][-1] > d["riser.lmrp.z"][0] + 0.5, "the LMRP rises"


@pytest.mark.parametrize("name", ["waves-2m", "waves-2m-current"])
def test_waves_2m(results, name):
    """docs/model.md §5.2-2 (paper Fig. 8): compensating mode while connected, a few cap-end hits after the
    disconnect, then at rest; flex-joint angles vary with the waves (and the current)."""
    d = results(name)
    i = split(d)
    before, after = contacts(d, i)
    assert before == 0, "no end-stop contact while connected"
    assert after >= 1
    assert d["tensioner.piston.stroke"][-1] < 0.05
    for a in ("riser.ufj.angle", "riser.lfj.angle"):
        assert np.degrees(np.ptp(d[a][: i])) > 0.5


def test_current_shifts_the_flex_joint_angles(results):
    a, b = results("waves-2m"), results("waves-2m-current")
    i = split(a)
    assert abs(np.mean(b["riser.lfj.angle"][:i]) - np.mean(a["riser.lfj.angle"][:i])) > np.radians(0.05)


def test_waves_3_5m(results):
    """docs/model.md §5.2-3 (paper Fig. 9): the piston hits the gland end while connected, on a crest, and the
    cylinder force spikes there."""
    d = results("waves-3.5m")
    i = split(d)
    y = d["tensioner.piston.stroke"][:i]
    assert y.max() >= 3.0, "reaches the gland-end stop while connected"
    assert d["tensioner.endstop.contacts"][i] > 0
    k = np.argmax(y)
    assert d["riser.platform.heave"][k] > 0, "on a crest (platform up)"
    # The force on the piston spikes at the hit: the gland-end stop arrests the extension, so the rod
    # force (the wire tension) and the stop force jump; `cylinder.force` is the hydraulic part only.
    T = d["riser.winch.tension"][:i]
    assert T.max() > 2 * T[0]
    assert abs(d["time"][np.argmax(T)] - d["time"][k]) < 0.1
    assert d["tensioner.endstop.force"][:i].min() < -0.5 * T[0]


def test_arv_holds_the_recoil(results):
    """Beyond the paper: with the anti-recoil valve the retraction is throttled to about 0.5 m/s and the
    piston does not slam into the cap-end stop."""
    d = results("calm-disconnect-arv")
    i = split(d)
    v = d["tensioner.piston.velocity"][i:]
    assert v.min() > -1.0
    plain = results("calm-disconnect")
    assert v.min() > 0.5 * plain["tensioner.piston.velocity"][i:].min()


def test_mud_column_drains_and_the_stack_gets_lighter(results):
    """calm-disconnect-mud (issue 10, the mud column): 1.5 SG mud up to the ring, the tensioner set for the
    mud-filled stack. While latched the wire carries the tensioner's holding force (the static link holds with
    the mud's weight in the statics); after the release the mud drains through the LMRP until its head balances
    the sea: the level ends within 1 m of z_open + (rho_w/rho_m)*(-z_open), with z_open the LMRP's height, and
    the drained volume is the bore area times the column's fall. The hung-off stack then weighs what the
    sea-water-filled one does: the rod force over the last 10 s is the calm case's stack weight within the
    seal's Coulomb friction."""
    d = results("calm-disconnect-mud")
    i = split(d)
    rho_w, g = 1025.0, 9.80665
    rho_m, level0 = 1.5 * rho_w, 5.0
    z_lfj = -85.0
    od, wall = 0.4064, 0.0159
    a_i = np.pi / 4 * (od - 2 * wall) ** 2
    assert d["riser.winch.tension"][i - 1] == pytest.approx(d["riser.winch.tension"][0], rel=1e-3)
    assert d["riser.mud.level"][i - 1] == level0 and d["riser.mud.drained_volume"][i - 1] == 0.0
    z_open = d["riser.lmrp.z"][-1]
    balance = z_open + rho_w / rho_m * (-z_open)
    assert abs(d["riser.mud.level"][-1] - balance) < 1.0, (d["riser.mud.level"][-1], balance)
    drained = a_i * ((level0 - z_lfj) - (d["riser.mud.level"][-1] - z_open))
    assert d["riser.mud.drained_volume"][-1] == pytest.approx(drained, rel=1e-9)
    assert d["riser.mud.flow_rate"][i:i + 5000].max() > 0, "flows out after the release"
    late = d["time"] > 78.0
    w_sea = fmu_value("riser_platform", "riser.stack_submerged_weight")
    friction = fmu_value("dat_tensioner", "friction.coulomb")
    assert abs(d["riser.winch.tension"][late].mean() - w_sea) < friction
    assert d["tensioner.endstop.contacts"][-1] - d["tensioner.endstop.contacts"][i] >= 1, "it recoils onto the stop"


def _log_decrement(d):
    """Period and damping ratio of the wire-tension ringing of the hung-off stack after its last cap-end
    contact: half the peak to peak of each cycle (about a centred one-period mean), a least-squares fit
    of ln(amplitude) against time over the 5.5 s after the last contact."""
    t, T, c = d["time"], d["riser.winch.tension"], d["tensioner.endstop.contacts"]
    t_last = t[np.nonzero(np.diff(c))[0][-1] + 1]
    m = (t > t_last + 0.5) & (t < t_last + 6.0)
    tt, y, w = t[m], T[m], 300
    z = (y - np.convolve(y, np.ones(w) / w, mode="same"))[w:-w]
    tz = tt[w:-w]
    up = np.nonzero((z[:-1] < 0) & (z[1:] >= 0))[0]
    amps = [0.5 * np.ptp(z[a:b]) for a, b in zip(up[:-1], up[1:])]
    mids = [tz[(a + b) // 2] for a, b in zip(up[:-1], up[1:])]
    period = np.mean(np.diff(tz[up]))
    sigma = -np.polyfit(mids, np.log(amps), 1)[0]
    return period, sigma * period / (2 * np.pi), len(amps)


def test_hung_off_stack_rings_at_its_first_axial_mode_with_the_specified_damping(results, tmp_path):
    """Regression (issue 10, "the hung-off stack rings for minutes": 0.2 % of critical, tau = 12 s). In the
    coupled calm-disconnect, after the last cap-end contact, the wire tension rings at the first axial mode
    of the hung-off stack: its period is the FMU's riser.axial_period within 1 %, and riser.axial_damping
    (1 % of critical) adds its damping to what the other dampers give (the same run with it at 0): the
    difference of the measured damping ratios is 1 % within 15 % (the dashpot is sized to first order on
    the mode of the wire, riser and LMRP; the tensioner's stop and the seal friction are not in that mode)."""
    d = results("calm-disconnect")
    out = tmp_path / "no-axial-damping"
    subprocess.run([COSIM, "run", str(ROOT / "examples" / "calm-disconnect.ssd"), "--set", "riser.riser.axial_damping=0",
                    "--output", str(out), "--quiet"], check=True, cwd=ROOT)
    d0 = np.genfromtxt(out / "results.csv", delimiter=",", names=True, deletechars="")
    period, zeta, n = _log_decrement(d)
    _, zeta0, _ = _log_decrement(d0)
    specified = fmu_value("riser_platform", "riser.axial_damping")
    assert n >= 12
    assert period == pytest.approx(fmu_value("riser_platform", "riser.axial_period"), rel=0.01)
    assert (zeta - zeta0) == pytest.approx(specified, rel=0.15), (zeta, zeta0)


@pytest.mark.parametrize("name,height", [("waves-2m", 2.0), ("waves-2m-current", 2.0), ("waves-3.5m", 3.5)])
def test_a_wave_crest_passes_the_platform_at_the_disconnect_as_in_the_paper(results, name, height):
    """Issue 8 moved the scenarios from the paper's axis [-8, 80] s to [0, 88] s and set waves.phase =
    omega*8 s, so that the wave is the paper's shifted by 8 s: at the disconnect (28 s here, 20 s in the
    paper) a crest passes x = 0. Closed form (Airy): eta(t) = H/2*cos(k*x - omega*t + phase), the ramp
    complete; at t = 28 s, omega*28 - phase = 20*omega = 4*pi, so eta = H/2*cos(k*x) with x the platform
    surge there and k from omega^2 = g*k*tanh(k*d). Tolerance 1e-4 of H/2: a phase error of 0.014 rad
    (2 ms of the 10 s wave) would exceed it; the surge is sampled at the same instant."""
    d = results(name)
    g, depth = fmu_value("riser_platform", "env.g"), fmu_value("riser_platform", "env.depth")
    omega = 2 * np.pi / 10.0
    k = omega ** 2 / g
    for _ in range(100):  # fixed point of the dispersion relation (converges: tanh(k*d) ~ 1 here)
        k = omega ** 2 / (g * np.tanh(k * depth))
    i = split(d)
    assert d["time"][i] == pytest.approx(T_DISCONNECT, abs=1e-9)
    eta, x = d["riser.wave.elevation"][i], d["riser.platform.surge"][i]
    assert eta == pytest.approx(height / 2 * np.cos(k * x), abs=1e-4 * height / 2), (eta, x)

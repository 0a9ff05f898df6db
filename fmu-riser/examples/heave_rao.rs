//! Steady-state heave and pitch RAOs of the platform in regular waves (connected, stand-in
//! tensioner, 30 s ramp): first-harmonic amplitudes at the wave frequency by a DFT over
//! [100, 300] s (20 wave periods, so a residual free heave/pitch oscillation from the ramp leaks
//! only weakly into the estimate).
//! cargo run -p fmu-riser --release --example heave_rao [T=10] [cdend=0.6] [force]
//! (`force`: Force coupling with the wire force held at tension_start, i.e. an ideal tensioner)
#[path = "../tests/support/standin.rs"]
mod standin;
use standin::SpringTensioner;
use riser_platform::system::{CouplingMode, Inputs, Params, RiserPlatform, SeaKind};

#[allow(clippy::field_reassign_with_default)]
fn main() {
    let mut p = Params::default();
    p.sea = SeaKind::Regular;
    p.t_disconnect = f64::INFINITY;
    p.ramp_start = -30.0;
    p.ramp_duration = 30.0;
    for a in std::env::args() {
        if let Some(v) = a.strip_prefix("cdend=") {
            p.spar_cd_end = v.parse().expect("cdend=<value>");
        }
        if a == "force" {
            p.coupling = CouplingMode::Force;
        }
        if let Some(v) = a.strip_prefix("T=") {
            p.wave_period = v.parse().expect("T=<seconds>");
        }
    }
    let omega = 2.0 * std::f64::consts::PI / p.wave_period;
    let t0 = -30.0;
    let h = 0.002;
    let mut m = RiserPlatform::new(p.clone(), t0).expect("parameters");
    let mut ts = SpringTensioner::new(p.tension_start, p.y0);
    let (t_a, t_b) = (100.0, 100.0 + 20.0 * p.wave_period);
    let mut acc = [[0.0f64; 2]; 3]; // eta, heave, pitch: (cos, sin) sums
    let mut count = 0usize;
    let n = ((t_b - t0) / h).round() as usize;
    for k in 0..n {
        let t = t0 + k as f64 * h;
        m.set_inputs(Inputs { payout_rate: ts.v, payout: ts.payout(), wire_force: p.tension_start, ..Default::default() });
        m.step(t, h).expect("step");
        let o = m.outputs();
        ts.step(o.winch_tension, h);
        let tt = t + h;
        if tt > t_a && tt <= t_b + 1e-9 {
            let (s, c) = (omega * tt).sin_cos();
            for (j, v) in [o.wave_elevation, o.platform_heave, o.platform_pitch].iter().enumerate() {
                acc[j][0] += v * c;
                acc[j][1] += v * s;
            }
            count += 1;
        }
    }
    let amp = |j: usize| 2.0 / count as f64 * (acc[j][0].hypot(acc[j][1]));
    let (eta, heave, pitch) = (amp(0), amp(1), amp(2));
    let k = riser_platform::waves::wave_number(omega, p.depth, p.g);
    println!(
        "T = {} s: wave amplitude {eta:.4} m, heave {heave:.4} m (RAO {:.3}), pitch {:.3} deg (per wave slope k·a: {:.2}), end-stop contacts {}",
        p.wave_period,
        heave / eta,
        pitch.to_degrees(),
        pitch / (k * eta),
        m.outputs().endstop_contacts
    );
}

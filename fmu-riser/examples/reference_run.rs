//! The reference run: regular waves H = 2 m, T = 10 s, ramp [0, 8] s, disconnect at 28 s,
//! [0, 88] s stepped as 88 000 calls of step(t, 0.001), the payout following a stand-in spring
//! tensioner. Prints the wall time and a few outputs.
//!
//! cargo run -p fmu-riser --release --example reference_run [calm|jonswap] [dt=<s>] [moor=<s>]
#[path = "../tests/support/standin.rs"]
mod standin;
use standin::SpringTensioner;
use riser_platform::system::{Inputs, Params, RiserPlatform, SeaKind};
use std::time::Instant;

fn main() {
    let calm = std::env::args().any(|a| a == "calm");
    let mut p = Params::default();
    if !calm {
        p.sea = SeaKind::Regular;
    }
    if std::env::args().any(|a| a == "jonswap") {
        p.sea = SeaKind::Jonswap;
    }
    for a in std::env::args() {
        if let Some(v) = a.strip_prefix("moor=") {
            p.mooring_dt = v.parse().expect("moor=<seconds>");
        }
        if let Some(v) = a.strip_prefix("dt=") {
            p.dt_internal = v.parse().expect("dt=<seconds>");
        }
    }
    let t0 = 0.0;
    let h = 0.001;
    let mut m = RiserPlatform::new(p.clone(), t0).expect("parameters");
    println!(
        "hull mass {:.1} t, stack mass {:.1} t, stack submerged weight {:.1} kN, tension_start/weight {:.3}, dt_internal {:.3e} s",
        m.hull_mass() / 1e3,
        m.stack_mass() / 1e3,
        m.stack_submerged_weight() / 1e3,
        p.tension_start / m.stack_submerged_weight(),
        m.dt_internal()
    );
    let sp = m.spar();
    println!(
        "spar: heave mass {:.1} t, C33 {:.3e} N/m, free heave period {:.3} s, C55 {:.3e} N·m/rad",
        sp.m[1][1] / 1e3,
        sp.c33,
        sp.heave_period(),
        sp.c55
    );
    let mut tens = SpringTensioner::new(p.tension_start, p.y0);
    let steps = 88_000;
    let start = Instant::now();
    let mut max_heave: f64 = 0.0;
    for k in 0..steps {
        let t = t0 + k as f64 * h;
        m.set_inputs(Inputs { payout_rate: tens.v, payout: tens.payout(), ..Default::default() });
        if let Err(e) = m.step(t, h) {
            println!("step failed at t = {t}: {e}");
            return;
        }
        let o = m.outputs();
        tens.step(o.winch_tension, h);
        if t > 8.0 && t < 28.0 {
            max_heave = max_heave.max(o.platform_heave.abs());
        }
        if k % 4000 == 0 {
            println!(
                "t {:6.2} heave {:7.4} surge {:7.4} pitch {:8.5} T_w {:9.1} T_top {:9.1} es {:9.1} lmrp_z {:8.3} conn {:9.1} y {:6.3} contacts {}",
                t + h,
                o.platform_heave,
                o.platform_surge,
                o.platform_pitch,
                o.winch_tension,
                o.riser_top_tension,
                o.endstop_force,
                o.lmrp_z,
                o.connector_force,
                tens.y,
                o.endstop_contacts
            );
        }
    }
    let wall = start.elapsed().as_secs_f64();
    println!("max |heave| in [0, 20] s: {max_heave:.4} m");
    println!("wall time for {steps} steps: {wall:.3} s");
}

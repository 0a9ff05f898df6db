//! Run the pure riser_platform model in process with zero payout and print CSV, for the FMPy
//! cross-check (tests/python/test_riser.py compares the FMU run in FMPy with this).
//!
//! usage: riser_run WAVE_HEIGHT START STOP STEP    (WAVE_HEIGHT 0 = calm; else regular, T = 10 s)

use riser_platform::system::{Params, RiserPlatform, SeaKind};

fn main() {
    let a: Vec<String> = std::env::args().skip(1).collect();
    if a.len() != 4 {
        eprintln!("usage: riser_run WAVE_HEIGHT START STOP STEP");
        std::process::exit(2);
    }
    let num = |s: &str| -> f64 { s.parse().expect("a number") };
    let (hw, t0, t1, h) = (num(&a[0]), num(&a[1]), num(&a[2]), num(&a[3]));
    let mut p = Params::default();
    if hw > 0.0 {
        p.sea = SeaKind::Regular;
        p.wave_height = hw;
        p.wave_period = 10.0;
    }
    let mut m = RiserPlatform::new(p, t0).expect("reference parameters are valid");
    let n = ((t1 - t0) / h).round() as usize;
    println!("time,winch.tension,platform.heave,platform.surge,lmrp.z,riser.top_tension");
    for k in 0..=n {
        let t = t0 + k as f64 * h;
        let o = m.outputs();
        println!("{:.17e},{:.17e},{:.17e},{:.17e},{:.17e},{:.17e}", t, o.winch_tension, o.platform_heave, o.platform_surge, o.lmrp_z, o.riser_top_tension);
        if k < n {
            m.step(t, h).expect("step");
        }
    }
}

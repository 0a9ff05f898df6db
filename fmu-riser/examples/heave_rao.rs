//! Steady-state heave RAO, pitch and surge amplitudes of the platform in regular waves (connected,
//! stand-in tensioner, 30 s ramp, amplitudes over [200, 270] s).
//! cargo run -p fmu-riser --release --example heave_rao [T=10] [cdend=0.6]
use riser_platform::standin::SpringTensioner;
use riser_platform::system::{Inputs, Params, RiserPlatform, SeaKind};
fn main() {
    let mut p = Params::default();
    p.sea = SeaKind::Regular;
    p.t_disconnect = f64::INFINITY;
    p.ramp_start = -30.0; p.ramp_duration = 30.0;
    for a in std::env::args() { if let Some(v) = a.strip_prefix("cdend=") { p.spar_cd_end = v.parse().unwrap(); } if let Some(v) = a.strip_prefix("T=") { p.wave_period = v.parse().unwrap(); } }
    let t0 = -30.0; let h = 0.002;
    let mut m = RiserPlatform::new(p.clone(), t0).unwrap();
    let mut ts = SpringTensioner::new(p.tension_start, p.y0);
    let (mut hmax, mut hmin, mut pmax, mut smax, mut emax, mut umax) = (f64::MIN, f64::MAX, 0.0f64, 0.0f64, 0.0f64, 0.0f64);
    let n = (300.0 / h) as usize;
    for k in 0..n {
        let t = t0 + k as f64 * h;
        m.set_inputs(Inputs { payout_rate: ts.v, payout: ts.payout(), ..Default::default() });
        m.step(t, h).unwrap();
        let o = m.outputs();
        ts.step(o.winch_tension, h);
        if t > 200.0 { hmax = hmax.max(o.platform_heave); hmin = hmin.min(o.platform_heave); pmax = pmax.max(o.platform_pitch.abs()); smax = smax.max(o.platform_surge.abs()); emax = emax.max(o.wave_elevation.abs()); umax = umax.max(o.ufj_angle.abs()); }
    }
    println!("T={} s: heave amplitude {:.4} m (wave amp {:.4}) -> RAO {:.3}; pitch amp {:.4} rad ({:.2} deg), surge amp {:.3} m, ufj {:.3} deg, contacts {}", p.wave_period, 0.5*(hmax-hmin), emax, 0.5*(hmax-hmin)/emax, pmax, pmax.to_degrees(), smax, umax.to_degrees(), m.outputs().endstop_contacts);
}

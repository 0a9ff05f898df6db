//! Run the pure tensioner model in process with a constant rod force and print CSV, for the FMPy
//! cross-check (tests/python/test_tensioner.py compares the FMU run in FMPy with this).
//!
//! usage: tensioner_run FORCE START STOP STEP    (FORCE "static" = cylinder.force_start)

use dat_tensioner::model::{Params, Tensioner};

fn main() {
    let a: Vec<String> = std::env::args().skip(1).collect();
    if a.len() != 4 {
        eprintln!("usage: tensioner_run FORCE|static START STOP STEP");
        std::process::exit(2);
    }
    let mut m = Tensioner::new(Params::default()).expect("reference parameters are valid");
    let force = if a[0] == "static" { m.force_start() } else { a[0].parse().expect("FORCE is a number") };
    let (t0, t1, h): (f64, f64, f64) = (a[1].parse().unwrap(), a[2].parse().unwrap(), a[3].parse().unwrap());
    let mut i = m.inputs();
    i.rod_force = force;
    m.set_inputs(i);
    let n = ((t1 - t0) / h).round() as usize;
    println!("time,piston.stroke,piston.velocity,lpv.p,hpv.p,lpv.T,hpv.T,cylinder.force");
    for k in 0..=n {
        let o = m.outputs();
        println!("{:.17e},{:.17e},{:.17e},{:.17e},{:.17e},{:.17e},{:.17e},{:.17e}", t0 + k as f64 * h, o.stroke, o.velocity, o.lpv_p, o.hpv_p, o.lpv_t, o.hpv_t, o.cylinder_force);
        if k < n {
            m.step(h).expect("step");
        }
    }
}

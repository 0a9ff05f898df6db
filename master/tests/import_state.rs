//! `cosim::import::Instance::serialize_state` and `deserialize_state` on the oscillator FMU: the
//! bytes of a state bring an instance (the same one or a second) back to it bit for bit, and bytes
//! that are not a state of this FMU are refused with the instance unchanged.

mod common;
use common::*;
use cosim::algorithm::Slave;
use cosim::import::Fmu;
use oscillator::fmu::vr;

fn started(fmu: &Fmu, name: &str) -> cosim::import::Instance {
    let mut i = fmu.instantiate(name, true, false).unwrap();
    i.set_real(&[vr::X0, vr::STIFFNESS], &[1.0, 4.0]).unwrap();
    i.setup_experiment(0.0, None).unwrap();
    i.enter_initialization_mode().unwrap();
    i.exit_initialization_mode().unwrap();
    i
}

fn steps(i: &mut cosim::import::Instance, from: usize, n: usize) -> Vec<[f64; 2]> {
    let h = 0.01;
    (from..from + n)
        .map(|k| {
            i.do_step(k as f64 * h, h, false).unwrap();
            let mut v = [0.0; 2];
            i.get_real(&[vr::X, vr::V], &mut v).unwrap();
            v
        })
        .collect()
}

#[test]
fn serialized_state_restores_the_same_and_a_second_instance_bit_for_bit() {
    let dir = tempfile::tempdir().unwrap();
    let mut fmu = Fmu::load(&oscillator_fmu(dir.path(), "oscillator.fmu", |s| s)).unwrap();
    fmu.load_binary().unwrap();
    let mut a = started(&fmu, "a");
    steps(&mut a, 0, 10);
    a.save_state().unwrap();
    let bytes = a.serialize_state().unwrap();
    assert!(!bytes.is_empty());
    let ahead = steps(&mut a, 10, 20);

    // back in the same instance
    a.deserialize_state(&bytes).unwrap();
    let again = steps(&mut a, 10, 20);
    assert_eq!(bits(&again), bits(&ahead));

    // into a second instance that has run elsewhere
    let mut b = started(&fmu, "b");
    steps(&mut b, 0, 3);
    b.deserialize_state(&bytes).unwrap();
    assert_eq!(bits(&steps(&mut b, 10, 20)), bits(&ahead));
}

#[test]
fn bytes_that_are_not_a_state_of_this_fmu_are_refused_and_the_instance_is_kept() {
    let dir = tempfile::tempdir().unwrap();
    let mut fmu = Fmu::load(&oscillator_fmu(dir.path(), "oscillator.fmu", |s| s)).unwrap();
    fmu.load_binary().unwrap();
    let mut a = started(&fmu, "a");
    steps(&mut a, 0, 5);
    let mut bytes = a.serialize_state().unwrap();
    let mut reference = started(&fmu, "r");
    steps(&mut reference, 0, 5);
    let want = steps(&mut reference, 5, 5);

    bytes[0] ^= 0xff; // the magic number
    let e = a.deserialize_state(&bytes).unwrap_err();
    assert!(e.to_string().contains("fmi2DeSerializeFMUstate"), "{e}");
    assert!(a.deserialize_state(&bytes[..4]).is_err());
    // the instance went on as if nothing had been tried
    assert_eq!(bits(&steps(&mut a, 5, 5)), bits(&want));
}

fn bits(v: &[[f64; 2]]) -> Vec<[u64; 2]> {
    v.iter().map(|p| [p[0].to_bits(), p[1].to_bits()]).collect()
}

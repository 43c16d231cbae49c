//! Eight threads, each with its own instance of the same FMU driven through the same valid
//! sequence, give bit for bit the outputs one thread gives alone (no shared mutable state between
//! instances of the library).

use super::child::unzipped;
use super::fmus::{load_all, Model};
use importer::ffi::*;
use importer::md::Causality;

const THREADS: usize = 8;
const STEPS: usize = 200;

/// Joint positions, velocities, torques and wrenches get a small deterministic excitation; every
/// other input stays at its start value (a quaternion or a goal must stay valid).
fn excited(name: &str) -> bool {
    let base = name.split('[').next().unwrap_or(name);
    let base = base.rsplit('.').next().unwrap_or(base);
    matches!(base, "q" | "qd" | "tau" | "tau_ff" | "f_ext" | "m_ext" | "f" | "m")
}

/// The bits of every Real output after each step, and of the last successful time.
fn run(m: &Model) -> Vec<u64> {
    let inst = m.instance("threads").unwrap_or_else(|e| panic!("{}: {e}", m.name));
    let inputs: Vec<(u32, f64, bool)> = m.by_type[0]
        .iter()
        .filter(|v| v.causality == Causality::Input)
        .map(|v| (v.value_reference, v.start_f64().unwrap_or(0.0), excited(&v.name)))
        .collect();
    let vrs: Vec<u32> = inputs.iter().map(|i| i.0).collect();
    assert!(inst.initialize(0.0, None) <= fmi2Warning, "{}: init:\n{}", m.name, inst.log().dump());
    let mut y = vec![0.0; m.real_outputs.len()];
    let mut bits = Vec::with_capacity(STEPS * (y.len() + 1));
    for k in 0..STEPS {
        let u: Vec<f64> = inputs
            .iter()
            .enumerate()
            .map(|(j, &(_, s, e))| if e { s + 0.01 * ((k + 3 * j) as f64 * 0.05).sin() } else { s })
            .collect();
        assert_eq!(inst.set_real(&vrs, &u), fmi2OK, "{}: setReal:\n{}", m.name, inst.log().dump());
        let s = inst.do_step(k as f64 * m.h, m.h);
        assert!(s <= fmi2Warning, "{}: step {k}: {s}\n{}", m.name, inst.log().dump());
        assert!(inst.get_real(&m.real_outputs, &mut y) <= fmi2Warning);
        bits.extend(y.iter().map(|x| x.to_bits()));
        let mut t = 0.0;
        assert_eq!(inst.get_real_status(fmi2LastSuccessfulTime, &mut t), fmi2OK);
        bits.push(t.to_bits());
    }
    bits
}

#[test]
fn eight_threads_compute_what_one_thread_computes() {
    let models = load_all(unzipped());
    for m in &models {
        let alone = run(m);
        let together: Vec<Vec<u64>> = std::thread::scope(|s| {
            (0..THREADS)
                .map(|_| s.spawn(|| run(m)))
                .collect::<Vec<_>>()
                .into_iter()
                .map(|h| h.join().unwrap())
                .collect()
        });
        for (k, t) in together.iter().enumerate() {
            let first = alone.iter().zip(t).position(|(a, b)| a != b);
            assert!(
                first.is_none(),
                "{}: thread {k} differs from the single-thread run at value {}",
                m.name,
                first.unwrap()
            );
        }
        println!(
            "{}: {THREADS} threads × {STEPS} steps × {} outputs bit-identical to one thread",
            m.name,
            m.real_outputs.len()
        );
    }
}

//! Shared helpers of the integration tests: locate and load the packaged FMUs, the PdBaseline
//! variable layout and its control law (computed independently of the FMU).
#![allow(dead_code)]

use importer::ffi::*;
use importer::{Fmu, Instance, LogRecord};
use std::path::PathBuf;

pub const N: usize = 7;

pub fn workspace_root() -> PathBuf {
    PathBuf::from(env!("CARGO_MANIFEST_DIR"))
}

pub fn fmu_path(model: &str) -> PathBuf {
    let target =
        std::env::var_os("CARGO_TARGET_DIR").map(PathBuf::from).unwrap_or_else(|| workspace_root().join("target"));
    let target = if target.is_absolute() { target } else { workspace_root().join(target) };
    target.join("fmu").join(format!("{model}.fmu"))
}

/// Load a packaged FMU; a missing archive fails with the command that builds it.
pub fn load(model: &str) -> Fmu {
    let p = fmu_path(model);
    if !p.is_file() {
        panic!("{} does not exist: build and package the FMUs first with `cargo xtask fmus`", p.display());
    }
    Fmu::load(&p).unwrap_or_else(|e| panic!("cannot load {}: {e}", p.display()))
}

pub fn pd() -> Fmu {
    load("PdBaseline")
}

/// Value references of PdBaseline, by group, from its modelDescription.
pub struct Pd {
    pub q: [u32; N],
    pub qd: [u32; N],
    pub q_ref: [u32; N],
    pub qd_ref: [u32; N],
    pub tau_ff: [u32; N],
    pub tau: [u32; N],
    pub kp: [u32; N],
    pub kd: [u32; N],
    pub tau_max: [u32; N],
    /// The 35 inputs in the order q, qd, q_ref, qd_ref, tau_ff.
    pub inputs: Vec<u32>,
}

impl Pd {
    pub fn new(fmu: &Fmu) -> Pd {
        let g = |base: &str| -> [u32; N] {
            std::array::from_fn(|i| fmu.md.vr(&format!("{base}[{}]", i + 1)).unwrap_or_else(|e| panic!("{e}")))
        };
        let (q, qd, q_ref, qd_ref, tau_ff) = (g("q"), g("qd"), g("q_ref"), g("qd_ref"), g("tau_ff"));
        let inputs = [q, qd, q_ref, qd_ref, tau_ff].concat();
        Pd { q, qd, q_ref, qd_ref, tau_ff, tau: g("tau"), kp: g("kp"), kd: g("kd"), tau_max: g("tau_max"), inputs }
    }
}

/// Start values of a group of Real parameters (`kp`, `kd`, `tau_max`).
pub fn starts(fmu: &Fmu, base: &str) -> [f64; N] {
    std::array::from_fn(|i| fmu.md.variable(&format!("{base}[{}]", i + 1)).unwrap().start_f64().unwrap())
}

/// One set of PdBaseline inputs.
#[derive(Clone, Copy, Debug)]
pub struct PdInputs {
    pub q: [f64; N],
    pub qd: [f64; N],
    pub q_ref: [f64; N],
    pub qd_ref: [f64; N],
    pub tau_ff: [f64; N],
}

impl PdInputs {
    pub fn flat(&self) -> [f64; 5 * N] {
        let mut v = [0.0; 5 * N];
        for i in 0..N {
            v[i] = self.q[i];
            v[N + i] = self.qd[i];
            v[2 * N + i] = self.q_ref[i];
            v[3 * N + i] = self.qd_ref[i];
            v[4 * N + i] = self.tau_ff[i];
        }
        v
    }
    /// A deterministic, smooth input sample at step k, with tracking errors of `scale` rad.
    pub fn sample(k: usize, scale: f64) -> PdInputs {
        let t = k as f64 * 1e-3;
        let f = |j: usize, w: f64, a: f64| a * (w * t + j as f64).sin();
        PdInputs {
            q: std::array::from_fn(|j| f(j, 3.0, 0.5) - f(j, 11.0, scale)),
            qd: std::array::from_fn(|j| f(j, 2.0, 0.3) - f(j, 7.0, scale)),
            q_ref: std::array::from_fn(|j| f(j, 3.0, 0.5)),
            qd_ref: std::array::from_fn(|j| f(j, 2.0, 0.3)),
            tau_ff: std::array::from_fn(|j| f(j, 5.0, 0.1)),
        }
    }
}

/// The PdBaseline law, computed independently: clamp(kp (q_ref − q) + kd (qd_ref − qd) + tau_ff, ±tau_max).
pub fn pd_law(kp: &[f64; N], kd: &[f64; N], tau_max: &[f64; N], u: &PdInputs) -> [f64; N] {
    std::array::from_fn(|i| {
        let raw = kp[i] * (u.q_ref[i] - u.q[i]) + kd[i] * (u.qd_ref[i] - u.qd[i]) + u.tau_ff[i];
        raw.clamp(-tau_max[i], tau_max[i])
    })
}

pub fn close(a: f64, b: f64) -> bool {
    (a - b).abs() <= 1e-12 + 1e-12 * b.abs()
}

pub fn assert_close(got: &[f64], want: &[f64], what: &str) {
    for (i, (g, w)) in got.iter().zip(want).enumerate() {
        assert!(close(*g, *w), "{what}: element {i}: got {g}, want {w}");
    }
}

/// Instantiate with the default configuration (logging on) or panic with the log. These tests pin
/// the PD law itself, so the nominal model's gravity compensation is switched off
/// (`robot = "none"`); tests/gravity_compensation.rs covers it.
pub fn instantiate(fmu: &Fmu, name: &str) -> Instance {
    let inst = fmu.instantiate(name).unwrap_or_else(|e| panic!("{e}"));
    if let Some(robot) = fmu.md.variable("robot") {
        assert_ok(inst.set_string(&[robot.value_reference], &["none"]), &inst, "robot = none");
    }
    inst
}

/// Instantiated and initialised (setupExperiment(0, no stop time) + enter/exit init): step mode at t = 0.
pub fn ready(fmu: &Fmu, name: &str) -> Instance {
    let inst = instantiate(fmu, name);
    assert_ok(inst.initialize(0.0, None), &inst, "initialize");
    inst
}

pub fn assert_ok(s: fmi2Status, inst: &Instance, what: &str) {
    assert_eq!(s, fmi2OK, "{what} returned {}; log:\n{}", importer::status_name(s), inst.log().dump());
}

pub fn assert_ok_or_warning(s: fmi2Status, inst: &Instance, what: &str) {
    assert!(
        s == fmi2OK || s == fmi2Warning,
        "{what} returned {}; log:\n{}",
        importer::status_name(s),
        inst.log().dump()
    );
}

/// `s` is fmi2Error and an error message (status fmi2Error) contains every needle (case-insensitive).
pub fn assert_refused(s: fmi2Status, inst: &Instance, what: &str, needles: &[&str]) -> LogRecord {
    assert_eq!(
        s,
        fmi2Error,
        "{what}: expected fmi2Error, got {}; log:\n{}",
        importer::status_name(s),
        inst.log().dump()
    );
    let found = inst.log().find(Some(fmi2Error), needles);
    assert!(
        !found.is_empty(),
        "{what}: returned fmi2Error but no error message contains all of {needles:?}; log:\n{}",
        inst.log().dump()
    );
    found[0].clone()
}

pub fn read_tau(inst: &Instance, pd: &Pd) -> [f64; N] {
    let mut v = [0.0; N];
    assert_ok(inst.get_real(&pd.tau, &mut v), inst, "fmi2GetReal(tau)");
    v
}

pub fn set_inputs(inst: &Instance, pd: &Pd, u: &PdInputs) -> fmi2Status {
    inst.set_real(&pd.inputs, &u.flat())
}

/// A file of the unzipped archive.
pub fn fmu_file(fmu: &Fmu, name: &str) -> Option<Vec<u8>> {
    std::fs::read(fmu.dir.as_ref()?.path().join(name)).ok()
}

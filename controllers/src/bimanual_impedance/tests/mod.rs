//! Tests of the bimanual impedance library (equations.md §E.2–§E.6) on the rig_lwr2 model.

mod adaptation;
mod estimation;
mod kinematics;
// mod law;
mod profile;
// mod simulation;

use crate::robot::Rig;

pub(super) fn rig() -> Rig {
    let robot = |name: &str| match name {
        "lwr4" => Ok(include_str!("../../../../robots/lwr4.json").to_string()),
        _ => Err(format!("no robot {name}")),
    };
    Rig::from_json(include_str!("../../../../robots/rig_lwr2.json"), "rig_lwr2", robot).unwrap()
}

/// xorshift, uniform in [−1, 1].
pub(super) struct Rng(pub u64);
impl Rng {
    pub fn next(&mut self) -> f64 {
        self.0 ^= self.0 << 13;
        self.0 ^= self.0 >> 7;
        self.0 ^= self.0 << 17;
        (self.0 >> 11) as f64 / (1u64 << 53) as f64 * 2.0 - 1.0
    }
    /// Standard normal (Box–Muller).
    pub fn normal(&mut self) -> f64 {
        let u1 = 0.5 * (self.next() + 1.0) + 1e-300;
        let u2 = 0.5 * (self.next() + 1.0);
        (-2.0 * u1.ln()).sqrt() * (std::f64::consts::TAU * u2).cos()
    }
    pub fn vec<const N: usize>(&mut self, scale: f64) -> [f64; N] {
        std::array::from_fn(|_| scale * self.next())
    }
}

/// A working pose of rig_lwr2 (both hands in front of the torso, elbows bent), mirrored arms.
pub(super) const Q_WORK: [f64; 14] = [0.3, 0.9, 0.2, -1.3, 0.2, 0.7, 0.1, -0.3, 0.9, -0.2, -1.3, -0.2, 0.7, -0.1];

/// A random configuration within the middle 60 % of every joint range.
pub(super) fn random_q(rig: &Rig, rng: &mut Rng) -> [f64; 14] {
    std::array::from_fn(|i| {
        let l = &rig.arms[i / 7].links[i % 7];
        0.5 * (l.lower + l.upper) + 0.3 * (l.upper - l.lower) * rng.next()
    })
}

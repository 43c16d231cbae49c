//! Tests of the DMP dynamics (equations.md §A, §C.1, §C.2, §D.1 where ν enters): discrete DMP in
//! `discrete.rs`, orientation DMPs in `orientation.rs`. Deterministic (fixed seeds, synthetic demos).

mod discrete;
mod orientation;

/// xorshift64, uniform in [−1, 1].
pub(crate) struct Rng(pub u64);
impl Rng {
    pub fn next(&mut self) -> f64 {
        self.0 ^= self.0 << 13;
        self.0 ^= self.0 >> 7;
        self.0 ^= self.0 << 17;
        (self.0 >> 11) as f64 / (1u64 << 53) as f64 * 2.0 - 1.0
    }
}

/// Minimum jerk 0 → 1 on s ∈ [0, 1].
pub(crate) fn min_jerk(s: f64) -> f64 {
    s * s * s * (10.0 - 15.0 * s + 6.0 * s * s)
}

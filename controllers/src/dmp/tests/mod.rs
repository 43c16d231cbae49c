//! Tests of the DMP dynamics (docs/methods.md §A, §C.1, §C.2, §D.1 where ν enters): discrete DMP in
//! `discrete.rs`, orientation DMPs in `orientation.rs`. Deterministic (fixed seeds, synthetic demos).

mod discrete;
mod orientation;

pub(crate) use crate::numerics::Rng;

/// Minimum jerk 0 → 1 on s ∈ [0, 1].
pub(crate) fn min_jerk(s: f64) -> f64 {
    s * s * s * (10.0 - 15.0 * s + 6.0 * s * s)
}

//! Absolute/relative wrenches dual to the exact §E.2 velocities (docs/methods.md §E.3).
//!
//! With (f₁, m₁), (f₂, m₂) the tool wrenches (base frame), `d = p₂ − p₁`, `u = tan(θ/4) n̂`:
//! ```text
//! F_a = f₁ + f₂                 M_a = m₁ + m₂ + ½ d × (f₂ − f₁)
//! F_r = ½ R_aᵀ (f₂ − f₁)        M_r = ½ R_aᵀ [(m₂ − m₁) − u × (m₁ + m₂)]
//! ```
//! so that `v_aᵀF_a + v_rᵀF_r = v₁ᵀw₁ + v₂ᵀw₂` and `[J_a; J_r]ᵀ F_e = [J₁ᵀw₁; J₂ᵀw₂]` (the
//! **[correction]** of seed 004 eq. 21–24). The map is linear and keeps whatever sign convention the
//! arm wrenches have; this module's callers pass the wrench the environment applies **to** each tool.

use super::jacobians::{PairGeometry, Vec12};
use nalgebra::{SVector, Vector3};

/// `[F_a; M_a; F_r; M_r]` (§E.3) from the arm wrenches `[f; m]` (base frame).
pub fn abs_rel_wrench(g: &PairGeometry, w1: &SVector<f64, 6>, w2: &SVector<f64, 6>) -> Vec12 {
    let (f1, m1) = (w1.fixed_rows::<3>(0).into_owned(), w1.fixed_rows::<3>(3).into_owned());
    let (f2, m2) = (w2.fixed_rows::<3>(0).into_owned(), w2.fixed_rows::<3>(3).into_owned());
    let rat = g.r_a.transpose();
    let f_a = f1 + f2; // §E.3
    let m_a = m1 + m2 + g.d.cross(&(f2 - f1)) * 0.5; // §E.3: total moment about p_a
    let f_r = rat * (f2 - f1) * 0.5; // §E.3
    let m_r = rat * ((m2 - m1) - g.u.cross(&(m1 + m2))) * 0.5; // §E.3 (the t-term dual to ω_a's)
    let mut out = Vec12::zeros();
    for (k, v) in [f_a, m_a, f_r, m_r].iter().enumerate() {
        out.fixed_rows_mut::<3>(3 * k).copy_from(v);
    }
    out
}

/// Splits a 12-vector into its four 3-vectors (abs linear, abs angular, rel linear, rel angular).
pub fn blocks(v: &Vec12) -> [Vector3<f64>; 4] {
    std::array::from_fn(|k| v.fixed_rows::<3>(3 * k).into_owned())
}

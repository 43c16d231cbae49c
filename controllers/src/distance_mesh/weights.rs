//! Imitation cost and weights (docs/methods.md §J.3; seed eq. 3–8, 18–22).
//!
//! ```text
//! w_i = 1/max(σ̂_i², σ_f²) / w_max              (§J.3 [choice]: w_max over all elements and the demonstrated grid)
//! δ_i = (d_i(θ) − d̂_i) / max(d̂_i, D₀)            (5)
//! c_cf = Σ_i w_i δ_i²                             (6)
//! J_cf = Σ_i 2 w_i δ_i / max(d̂_i, D₀) · ∂d_i/∂θ   (8)
//! ```
//! Manipulability weighting, 1-D form (§J.3 [choice]): `‖f_i‖² = ‖a_iᵀ(J_{p_j} − J_{p_i})‖²`, the
//! squared norm of row i of J_d, multiplying w_i (`W_t = D_man Σ̂_t⁻¹`, seed eq. 21).

use super::mesh::Row14;

/// §J.3 D₀ = 5 cm: the floor of the denominator of the relative deviation (contact edges have d̂ → 0).
pub const D0: f64 = 0.05;

/// The unnormalised weight `1/max(σ̂², σ_f²)`.
pub fn inverse_variance(var: f64, sigma_floor: f64) -> f64 {
    1.0 / var.max(sigma_floor * sigma_floor)
}

/// `max(d̂, D₀)`.
pub fn scale(d_hat: f64, d0: f64) -> f64 {
    d_hat.max(d0)
}

/// Eq. (5).
pub fn relative_deviation(d: f64, d_hat: f64, d0: f64) -> f64 {
    (d - d_hat) / scale(d_hat, d0)
}

/// Eq. (6) over elements `(w_i, d_i, d̂_i)`.
pub fn cost(terms: impl Iterator<Item = (f64, f64, f64)>, d0: f64) -> f64 {
    terms.map(|(w, d, dh)| w * relative_deviation(d, dh, d0).powi(2)).sum()
}

/// Eq. (8): `∂c_cf/∂θ` with the weights and d̂ held fixed, from the rows of J_d.
pub fn cost_gradient<'a>(terms: impl Iterator<Item = (f64, f64, f64, &'a Row14)>, d0: f64) -> Row14 {
    let mut g = Row14::zeros();
    for (w, d, dh, row) in terms {
        g += row * (2.0 * w * relative_deviation(d, dh, d0) / scale(dh, d0));
    }
    g
}

/// The 1-D manipulability `‖f_i‖² = ‖∂d_i/∂θ‖²` (§J.3 [choice]).
pub fn manipulability_1d(row: &Row14) -> f64 {
    row.norm_squared()
}

//! Dense helpers on faer matrices (used by the ProMP modules, docs/methods.md §H): symmetric checks,
//! Cholesky factors, symmetric eigen-decompositions. Never an explicit inverse (§H.3).

use faer::linalg::triangular_solve::solve_lower_triangular_in_place;
use faer::{Mat, MatRef, Par, Side};

/// Why a matrix was refused; `what` names the quantity.
#[derive(Clone, Debug, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum LinalgError {
    #[error("{what}: {rows}x{cols} matrix is not square")]
    NotSquare { what: String, rows: usize, cols: usize },
    #[error("{what}: entry ({i}, {j}) = {value} is not finite")]
    NotFinite { what: String, i: usize, j: usize, value: f64 },
    #[error("{what}: not symmetric, entries ({i}, {j}) = {upper} and ({j}, {i}) = {lower} differ by {diff:e}")]
    NotSymmetric { what: String, i: usize, j: usize, upper: f64, lower: f64, diff: f64 },
    /// faer's Cholesky factorisation failed (`detail`: its error).
    #[error("{what}: not positive definite (Cholesky failed: {detail})")]
    NotPositiveDefinite { what: String, detail: String },
    /// faer's symmetric eigen-decomposition failed (`detail`: its error).
    #[error("{what}: eigen-decomposition failed ({detail})")]
    Eigen { what: String, detail: String },
}

/// The FMU and CLI boundary take the message.
impl From<LinalgError> for String {
    fn from(e: LinalgError) -> String {
        e.to_string()
    }
}

/// Relative asymmetry accepted for a "symmetric" matrix read from a file or built by products
/// (round-off of `G Σ Gᵀ` is ~1e-16 relative; a transposed or corrupted matrix is far above this).
pub const SYMMETRY_TOLERANCE: f64 = 1e-9;

/// Checks that `m` is square, finite and symmetric to [`SYMMETRY_TOLERANCE`] (relative to its
/// largest entry). `what` names the quantity in the error.
pub fn check_symmetric(m: MatRef<'_, f64>, what: &str) -> Result<(), LinalgError> {
    let n = m.nrows();
    if m.ncols() != n {
        return Err(LinalgError::NotSquare { what: what.to_string(), rows: n, cols: m.ncols() });
    }
    let mut scale = 0.0f64;
    for j in 0..n {
        for i in 0..n {
            let v = m[(i, j)];
            if !v.is_finite() {
                return Err(LinalgError::NotFinite { what: what.to_string(), i, j, value: v });
            }
            scale = scale.max(v.abs());
        }
    }
    for j in 0..n {
        for i in 0..j {
            let diff = (m[(i, j)] - m[(j, i)]).abs();
            if diff > SYMMETRY_TOLERANCE * scale {
                let (upper, lower) = (m[(i, j)], m[(j, i)]);
                return Err(LinalgError::NotSymmetric { what: what.to_string(), i, j, upper, lower, diff });
            }
        }
    }
    Ok(())
}

/// `(m + mᵀ)/2`: removes the round-off asymmetry of products before factorising.
pub fn symmetrised(m: MatRef<'_, f64>) -> Mat<f64> {
    Mat::from_fn(m.nrows(), m.ncols(), |i, j| 0.5 * (m[(i, j)] + m[(j, i)]))
}

/// Lower Cholesky factor L (L Lᵀ = m) of a symmetric matrix; an error naming `what` when m is not
/// symmetric positive definite. The upper triangle of the result is zero.
pub fn cholesky(m: MatRef<'_, f64>, what: &str) -> Result<Mat<f64>, LinalgError> {
    check_symmetric(m, what)?;
    let llt = m
        .llt(Side::Lower)
        .map_err(|e| LinalgError::NotPositiveDefinite { what: what.to_string(), detail: format!("{e:?}") })?;
    let l = llt.L();
    Ok(Mat::from_fn(m.nrows(), m.ncols(), |i, j| if i >= j { l[(i, j)] } else { 0.0 }))
}

/// Solves `L X = rhs` in place for lower-triangular L.
pub fn solve_lower(l: MatRef<'_, f64>, rhs: &mut Mat<f64>) {
    solve_lower_triangular_in_place(l, rhs.as_mut(), Par::Seq);
}

/// Eigen-decomposition of a symmetric matrix: eigenvalues ascending and the orthonormal
/// eigenvectors as the columns of U.
pub fn sym_eigen(m: MatRef<'_, f64>, what: &str) -> Result<(Vec<f64>, Mat<f64>), LinalgError> {
    check_symmetric(m, what)?;
    let evd = m
        .self_adjoint_eigen(Side::Lower)
        .map_err(|e| LinalgError::Eigen { what: what.to_string(), detail: format!("{e:?}") })?;
    let s = evd.S().column_vector();
    let values: Vec<f64> = (0..m.nrows()).map(|i| s[i]).collect();
    Ok((values, evd.U().to_owned()))
}

/// `U diag(values) Uᵀ`, symmetrised.
pub fn from_eigen(values: &[f64], u: MatRef<'_, f64>) -> Mat<f64> {
    let scaled = Mat::from_fn(u.nrows(), u.ncols(), |i, j| u[(i, j)] * values[j]);
    symmetrised((&scaled * u.transpose()).as_ref())
}

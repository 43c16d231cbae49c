//! Dense helpers on faer matrices shared by the ProMP modules (equations.md §H): symmetric checks,
//! Cholesky factors, symmetric eigen-decompositions. Never an explicit inverse (§H.3).

use faer::linalg::triangular_solve::solve_lower_triangular_in_place;
use faer::{Mat, MatRef, Par, Side};

/// Relative asymmetry accepted for a "symmetric" matrix read from a file or built by products
/// (round-off of `G Σ Gᵀ` is ~1e-16 relative; a transposed or corrupted matrix is far above this).
pub const SYMMETRY_TOLERANCE: f64 = 1e-9;

/// Checks that `m` is square, finite and symmetric to [`SYMMETRY_TOLERANCE`] (relative to its
/// largest entry). `what` names the quantity in the error.
pub fn check_symmetric(m: MatRef<'_, f64>, what: &str) -> Result<(), String> {
    let n = m.nrows();
    if m.ncols() != n {
        return Err(format!("{what}: {}x{} matrix is not square", n, m.ncols()));
    }
    let mut scale = 0.0f64;
    for j in 0..n {
        for i in 0..n {
            let v = m[(i, j)];
            if !v.is_finite() {
                return Err(format!("{what}: entry ({i}, {j}) = {v} is not finite"));
            }
            scale = scale.max(v.abs());
        }
    }
    for j in 0..n {
        for i in 0..j {
            let diff = (m[(i, j)] - m[(j, i)]).abs();
            if diff > SYMMETRY_TOLERANCE * scale {
                return Err(format!(
                    "{what}: not symmetric, entries ({i}, {j}) = {} and ({j}, {i}) = {} differ by {diff:e}",
                    m[(i, j)],
                    m[(j, i)]
                ));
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
pub fn cholesky(m: MatRef<'_, f64>, what: &str) -> Result<Mat<f64>, String> {
    check_symmetric(m, what)?;
    let llt = m.llt(Side::Lower).map_err(|e| format!("{what}: not positive definite (Cholesky failed: {e:?})"))?;
    let l = llt.L();
    Ok(Mat::from_fn(m.nrows(), m.ncols(), |i, j| if i >= j { l[(i, j)] } else { 0.0 }))
}

/// Solves `L X = rhs` in place for lower-triangular L.
pub fn solve_lower(l: MatRef<'_, f64>, rhs: &mut Mat<f64>) {
    solve_lower_triangular_in_place(l, rhs.as_mut(), Par::Seq);
}

/// Eigen-decomposition of a symmetric matrix: eigenvalues ascending and the orthonormal
/// eigenvectors as the columns of U.
pub fn sym_eigen(m: MatRef<'_, f64>, what: &str) -> Result<(Vec<f64>, Mat<f64>), String> {
    check_symmetric(m, what)?;
    let evd = m.self_adjoint_eigen(Side::Lower).map_err(|e| format!("{what}: eigen-decomposition failed ({e:?})"))?;
    let s = evd.S().column_vector();
    let values: Vec<f64> = (0..m.nrows()).map(|i| s[i]).collect();
    Ok((values, evd.U().to_owned()))
}

/// `U diag(values) Uᵀ`, symmetrised.
pub fn from_eigen(values: &[f64], u: MatRef<'_, f64>) -> Mat<f64> {
    let scaled = Mat::from_fn(u.nrows(), u.ncols(), |i, j| u[(i, j)] * values[j]);
    symmetrised((&scaled * u.transpose()).as_ref())
}

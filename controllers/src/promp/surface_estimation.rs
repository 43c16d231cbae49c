//! Symmetry-surface estimation from the two arms' trajectories (docs/methods.md §H.4, thesis ch. 4).
//!
//! Plane: PCA of the mid-points `m_t = (p₁,t + p₂,t)/2` (normal = least-variance direction, through
//! their centroid), normal oriented so that `nᵀ mean(p₁ − p₂) ≥ 0` (arm 1 on the positive side; the
//! per-demo normals then agree in sign and their covariance is meaningful). Nearly collinear
//! mid-points leave the normal undetermined about the line: the normal is then the mean of p₁ − p₂
//! made orthogonal to the line (so the plane still contains it), or just the mean when the mid-points
//! coincide. Sphere: the centre minimises the squared distance to every line through (p₁,t, p₂,t):
//! `Σ (I − d dᵀ) C = Σ (I − d dᵀ) p₁,t`, a 3×3 solve, singular when the lines are parallel
//! (the plane-symmetric case). Cylinder: the same in XY. **[correction §H.4]** Radius = mean of
//! ‖m_t − C‖ (horizontal for the cylinder).

use super::error::{invalid, PrompError};
use super::model::ProMp;
use super::symmetry::{Surface, SurfaceKind};
use nalgebra::{Matrix2, Matrix3, SymmetricEigen, Vector2, Vector3};

/// Mid-point variance ratio (λ_mid / λ_max of the scatter) below which they count as collinear.
pub const COLLINEAR_TOLERANCE: f64 = 1e-6;
/// λ_min / λ_max of the line system below which the lines count as parallel (planar symmetry):
/// λ_min ≈ T (spread/R)², so this refuses R larger than ~1e5 × the spread of the mid-points.
pub const PARALLEL_TOLERANCE: f64 = 1e-10;

/// Simultaneous positions of arm 1 and arm 2.
type Pair = (Vector3<f64>, Vector3<f64>);

fn pairs(t1: &[[f64; 3]], t2: &[[f64; 3]]) -> Result<Vec<Pair>, PrompError> {
    if t1.len() != t2.len() || t1.is_empty() {
        return Err(invalid!(
            "surface estimation",
            "trajectories have {} and {} samples, equal and > 0 needed",
            t1.len(),
            t2.len()
        ));
    }
    let out: Vec<_> = t1.iter().zip(t2).map(|(a, b)| (Vector3::from(*a), Vector3::from(*b))).collect();
    if let Some((t, _)) = out.iter().enumerate().find(|(_, (a, b))| a.iter().chain(b.iter()).any(|v| !v.is_finite())) {
        return Err(invalid!("surface estimation", "sample {t} is not finite"));
    }
    Ok(out)
}

/// Symmetric eigen-decomposition with ascending eigenvalues.
fn eigen_sorted(m: Matrix3<f64>) -> (Vector3<f64>, Matrix3<f64>) {
    let e = SymmetricEigen::new(m);
    let mut idx = [0, 1, 2];
    idx.sort_by(|&a, &b| e.eigenvalues[a].total_cmp(&e.eigenvalues[b]));
    (Vector3::from_fn(|i, _| e.eigenvalues[idx[i]]), Matrix3::from_fn(|r, c| e.eigenvectors[(r, idx[c])]))
}

/// Plane by PCA of the mid-points (§H.4).
pub fn estimate_plane(t1: &[[f64; 3]], t2: &[[f64; 3]]) -> Result<Surface, PrompError> {
    let p = pairs(t1, t2)?;
    let n_pts = p.len() as f64;
    let mids: Vec<Vector3<f64>> = p.iter().map(|(a, b)| 0.5 * (a + b)).collect();
    let centroid = mids.iter().sum::<Vector3<f64>>() / n_pts;
    let sep = p.iter().map(|(a, b)| a - b).sum::<Vector3<f64>>() / n_pts;
    let scatter: Matrix3<f64> = mids.iter().map(|m| (m - centroid) * (m - centroid).transpose()).sum();
    let (vals, vecs) = eigen_sorted(scatter);
    let mut n = if vals[1] > COLLINEAR_TOLERANCE * vals[2] {
        vecs.column(0).into_owned()
    } else if vals[2] > 0.0 {
        let line = vecs.column(2).into_owned();
        sep - sep.dot(&line) * line
    } else {
        sep
    };
    if !(n.norm() > 1e-12 * (1.0 + centroid.norm())) {
        return Err(invalid!(
            "surface estimation",
            "the plane normal is undetermined (collinear mid-points and mean arm separation {sep:?} along them)"
        ));
    }
    n.normalize_mut();
    if n.dot(&sep) < 0.0 {
        n = -n;
    }
    Surface::plane(n, -n.dot(&centroid))
}

/// Least-squares intersection of lines (point p, unit direction d) in 2-D or 3-D (§H.4).
macro_rules! line_centre {
    ($lines:expr, $mat:ty, $vec:ty, $what:expr) => {{
        let mut q = <$mat>::zeros();
        let mut rhs = <$vec>::zeros();
        for (p, d) in $lines {
            let proj = <$mat>::identity() - d * d.transpose();
            q += proj;
            rhs += proj * p;
        }
        let e = q.symmetric_eigen();
        let (lo, hi) = (e.eigenvalues.min(), e.eigenvalues.max());
        if !(lo > PARALLEL_TOLERANCE * hi) {
            return Err(PrompError::ParallelLines { kind: $what.to_string(), lo, hi });
        }
        q.cholesky()
            .ok_or_else(|| invalid!(format!("surface estimation ({})", $what), "line system not positive definite"))?
            .solve(&rhs)
    }};
}

fn lines<'a>(p: &'a [Pair], scale: f64) -> impl Iterator<Item = (Vector3<f64>, Vector3<f64>)> + 'a {
    // Pairs closer than 1e-9 × the workspace scale have no usable direction.
    p.iter().filter(move |(a, b)| (a - b).norm() > 1e-9 * scale).map(|(a, b)| (*a, (a - b).normalize()))
}

fn scale(p: &[Pair]) -> f64 {
    p.iter().map(|(a, b)| a.norm().max(b.norm())).fold(1e-300, f64::max)
}

/// Sphere centre from the lines, radius = mean ‖m_t − C‖ (§H.4).
pub fn estimate_sphere(t1: &[[f64; 3]], t2: &[[f64; 3]]) -> Result<Surface, PrompError> {
    let p = pairs(t1, t2)?;
    let c: Vector3<f64> = line_centre!(lines(&p, scale(&p)), Matrix3<f64>, Vector3<f64>, "sphere");
    let r = p.iter().map(|(a, b)| (0.5 * (a + b) - c).norm()).sum::<f64>() / p.len() as f64;
    Surface::sphere(c, r)
}

/// Vertical-cylinder axis from the horizontal projections of the lines, radius = mean horizontal
/// distance of the mid-points (§H.4).
pub fn estimate_cylinder(t1: &[[f64; 3]], t2: &[[f64; 3]]) -> Result<Surface, PrompError> {
    let p = pairs(t1, t2)?;
    let s = scale(&p);
    let flat = p.iter().filter_map(|(a, b)| {
        let d = Vector2::new(a.x - b.x, a.y - b.y);
        (d.norm() > 1e-9 * s).then(|| (Vector2::new(a.x, a.y), d.normalize()))
    });
    let c: Vector2<f64> = line_centre!(flat, Matrix2<f64>, Vector2<f64>, "cylinder");
    let r = p.iter().map(|(a, b)| (Vector2::new(0.5 * (a.x + b.x), 0.5 * (a.y + b.y)) - c).norm()).sum::<f64>()
        / p.len() as f64;
    Surface::cylinder([c.x, c.y], r)
}

pub fn estimate_surface(kind: SurfaceKind, t1: &[[f64; 3]], t2: &[[f64; 3]]) -> Result<Surface, PrompError> {
    match kind {
        SurfaceKind::Plane => estimate_plane(t1, t2),
        SurfaceKind::Sphere => estimate_sphere(t1, t2),
        SurfaceKind::Cylinder => estimate_cylinder(t1, t2),
    }
}

/// The surface of the two ProMPs' mean trajectories on `n_times` evenly spaced normalised times.
pub fn estimate_from_promps(kind: SurfaceKind, p1: &ProMp, p2: &ProMp, n_times: usize) -> Result<Surface, PrompError> {
    estimate_surface(kind, &p1.mean_trajectory(n_times)?, &p2.mean_trajectory(n_times)?)
}

/// Per-demonstration estimates, their mean and unbiased covariance ([`Surface::params`] layout, §H.4).
#[derive(Clone, Debug, PartialEq)]
pub struct SurfaceStatistics {
    pub estimates: Vec<Surface>,
    pub mean: Vec<f64>,
    pub cov: Vec<Vec<f64>>,
}

/// Estimates the surface from each demo pair (demo k of arm 1 with demo k of arm 2, equal lengths).
pub fn surface_statistics(
    kind: SurfaceKind,
    demos1: &[Vec<[f64; 3]>],
    demos2: &[Vec<[f64; 3]>],
) -> Result<SurfaceStatistics, PrompError> {
    if demos1.len() != demos2.len() || demos1.len() < 2 {
        return Err(invalid!(
            "surface statistics",
            "{} and {} demos, equal numbers >= 2 needed",
            demos1.len(),
            demos2.len()
        ));
    }
    let estimates: Vec<Surface> = demos1
        .iter()
        .zip(demos2)
        .enumerate()
        .map(|(k, (a, b))| estimate_surface(kind, a, b).map_err(|e| e.context(format!("demo pair {k}"))))
        .collect::<Result<_, _>>()?;
    let params: Vec<Vec<f64>> = estimates.iter().map(|s| s.params()).collect();
    let (k, n) = (params.len() as f64, params[0].len());
    let mean: Vec<f64> = (0..n).map(|i| params.iter().map(|p| p[i]).sum::<f64>() / k).collect();
    let cov = (0..n)
        .map(|i| {
            (0..n)
                .map(|j| params.iter().map(|p| (p[i] - mean[i]) * (p[j] - mean[j])).sum::<f64>() / (k - 1.0))
                .collect()
        })
        .collect();
    Ok(SurfaceStatistics { estimates, mean, cov })
}

//! Symmetry surfaces and the symmetrisation of 3-D Gaussians (docs/methods.md §H.2).
//!
//! Plane `nᵀx + d = 0` (unit n): `x_s = H x + L`, `H = I − 2nnᵀ`, `L = −2nd`, `Σ_s = HΣHᵀ`.
//! Sphere (centre C, radius R) / vertical cylinder (axis through (x_C, y_C)): with r = ‖x − C‖
//! (horizontal distance for the cylinder) and u the unit radial direction, `x_s = C + (2R − r) u`,
//! valid for 0 < r < 2R. **[correction §H.2]** `Σ_s = J Σ Jᵀ` with the Jacobian of that map,
//! `k = (2R − r)/r`: sphere `J = −uuᵀ + k(I − uuᵀ)`, cylinder `J = −uuᵀ + k ttᵀ + e_z e_zᵀ`.
//! Every map here is an involution (x_s of x_s is x) and `J(x_s) J(x) = I`, so reflecting twice
//! returns (μ, Σ) exactly up to round-off.

use super::error::{invalid, PrompError};
use nalgebra::{Matrix3, Vector3};
use serde::{Deserialize, Serialize};

/// Kind of a symmetry surface (selects the parameter layout of [`Surface::params`]).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub enum SurfaceKind {
    Plane,
    Sphere,
    Cylinder,
}

impl SurfaceKind {
    /// Length of [`Surface::params`]: 4 for plane and sphere, 3 for the cylinder.
    pub fn n_params(self) -> usize {
        if self == Self::Cylinder {
            3
        } else {
            4
        }
    }
}

/// A symmetry surface. Build with [`Surface::plane`], [`Surface::sphere`], [`Surface::cylinder`]
/// (validated; the plane normal is normalised); a deserialised value is validated on use.
#[derive(Clone, Copy, Debug, PartialEq, Serialize, Deserialize)]
pub enum Surface {
    /// `nᵀx + d = 0`, n unit.
    Plane {
        n: [f64; 3],
        d: f64,
    },
    Sphere {
        c: [f64; 3],
        r: f64,
    },
    /// Vertical axis (along z) through `c_xy`.
    Cylinder {
        c_xy: [f64; 2],
        r: f64,
    },
}

fn finite(what: &str, v: &[f64]) -> Result<(), PrompError> {
    match v.iter().find(|x| !x.is_finite()) {
        Some(x) => Err(invalid!("symmetry surface", "{what} {v:?} has a non-finite entry {x}")),
        None => Ok(()),
    }
}

/// (centre at the point's height, R, r, unit radial direction u).
type Radial = (Vector3<f64>, f64, f64, Vector3<f64>);

/// Relative tolerance on ‖n‖ = 1 for a stored plane.
const UNIT_TOLERANCE: f64 = 1e-9;

impl Surface {
    /// Plane `nᵀx + d = 0`; n and d are divided by ‖n‖.
    pub fn plane(n: Vector3<f64>, d: f64) -> Result<Self, PrompError> {
        finite("plane normal", n.as_slice())?;
        finite("plane offset", &[d])?;
        let norm = n.norm();
        if !(norm > 1e-300) {
            return Err(invalid!("symmetry surface", "plane normal {n:?} has zero length"));
        }
        let u = n / norm;
        Ok(Self::Plane { n: [u.x, u.y, u.z], d: d / norm })
    }
    pub fn sphere(c: Vector3<f64>, r: f64) -> Result<Self, PrompError> {
        let s = Self::Sphere { c: [c.x, c.y, c.z], r };
        s.validate()?;
        Ok(s)
    }
    pub fn cylinder(c_xy: [f64; 2], r: f64) -> Result<Self, PrompError> {
        let s = Self::Cylinder { c_xy, r };
        s.validate()?;
        Ok(s)
    }

    pub fn validate(&self) -> Result<(), PrompError> {
        match *self {
            Self::Plane { n, d } => {
                finite("plane normal", &n)?;
                finite("plane offset", &[d])?;
                let norm = Vector3::from(n).norm();
                if (norm - 1.0).abs() > UNIT_TOLERANCE {
                    return Err(invalid!("symmetry surface", "plane normal {n:?} has length {norm}, 1 expected"));
                }
            }
            Self::Sphere { c, r } => {
                finite("sphere centre", &c)?;
                positive_radius("sphere", r)?;
            }
            Self::Cylinder { c_xy, r } => {
                finite("cylinder axis", &c_xy)?;
                positive_radius("cylinder", r)?;
            }
        }
        Ok(())
    }

    pub fn kind(&self) -> SurfaceKind {
        match self {
            Self::Plane { .. } => SurfaceKind::Plane,
            Self::Sphere { .. } => SurfaceKind::Sphere,
            Self::Cylinder { .. } => SurfaceKind::Cylinder,
        }
    }

    /// Parameter vector: plane `[n_x, n_y, n_z, d]`, sphere `[c_x, c_y, c_z, R]`, cylinder `[c_x, c_y, R]`
    /// (§H.4 parameter covariance, §H.6 ρ).
    pub fn params(&self) -> Vec<f64> {
        match *self {
            Self::Plane { n, d } => vec![n[0], n[1], n[2], d],
            Self::Sphere { c, r } => vec![c[0], c[1], c[2], r],
            Self::Cylinder { c_xy, r } => vec![c_xy[0], c_xy[1], r],
        }
    }

    /// Inverse of [`Surface::params`]; a plane's (n, d) are normalised by ‖n‖ (so a sampled ρ of
    /// Robust Symmetric Learning, §H.6, is always a valid plane).
    pub fn from_params(kind: SurfaceKind, p: &[f64]) -> Result<Self, PrompError> {
        let want = kind.n_params();
        if p.len() != want {
            return Err(invalid!("symmetry surface", "{kind:?} needs {want} parameters, got {}", p.len()));
        }
        match kind {
            SurfaceKind::Plane => Self::plane(Vector3::new(p[0], p[1], p[2]), p[3]),
            SurfaceKind::Sphere => Self::sphere(Vector3::new(p[0], p[1], p[2]), p[3]),
            SurfaceKind::Cylinder => Self::cylinder([p[0], p[1]], p[2]),
        }
    }

    /// Radial geometry of a curved surface at x: (centre projected to x's height, R, r, u).
    fn radial(&self, x: &Vector3<f64>) -> Option<Result<Radial, PrompError>> {
        let (c, rad) = match *self {
            Self::Plane { .. } => return None,
            Self::Sphere { c, r } => (Vector3::from(c), r),
            Self::Cylinder { c_xy, r } => (Vector3::new(c_xy[0], c_xy[1], x.z), r),
        };
        let v = x - c;
        let r = v.norm();
        // r = 0: no radial direction; r ≥ 2R: the image would lie beyond the centre (§H.2: refuse).
        if !(r > 1e-12 * rad) || !(r < 2.0 * rad) {
            return Some(Err(invalid!(
                "symmetry map",
                "point {x:?} is at radial distance {r:e} from the {:?} centre, valid range is (0, 2R) with R = {rad}",
                self.kind()
            )));
        }
        Some(Ok((c, rad, r, v / r)))
    }

    /// The symmetric point of x (§H.2).
    pub fn reflect_point(&self, x: &Vector3<f64>) -> Result<Vector3<f64>, PrompError> {
        finite("point", x.as_slice())?;
        self.validate()?;
        match self.radial(x) {
            None => {
                let (h, l) = self.plane_hl();
                Ok(h * x + l)
            }
            Some(g) => {
                let (c, big_r, r, u) = g?;
                Ok(c + (2.0 * big_r - r) * u)
            }
        }
    }

    /// Jacobian ∂x_s/∂x of [`Surface::reflect_point`] at x (§H.2 [correction]).
    pub fn jacobian(&self, x: &Vector3<f64>) -> Result<Matrix3<f64>, PrompError> {
        finite("point", x.as_slice())?;
        self.validate()?;
        match self.radial(x) {
            None => Ok(self.plane_hl().0),
            Some(g) => {
                let (_, big_r, r, u) = g?;
                let k = (2.0 * big_r - r) / r;
                let uu = u * u.transpose();
                Ok(match self {
                    Self::Cylinder { .. } => {
                        let ez = Vector3::z();
                        let t = ez.cross(&u);
                        -uu + k * t * t.transpose() + ez * ez.transpose()
                    }
                    _ => -uu + k * (Matrix3::identity() - uu),
                })
            }
        }
    }

    /// `(μ_s, Σ_s) = (x_s(μ), J(μ) Σ J(μ)ᵀ)` (§H.2; for the plane J = H, so `Σ_s = HΣHᵀ`). Σ must be
    /// finite and symmetric; the result is symmetrised.
    pub fn reflect_gaussian(
        &self,
        mu: &Vector3<f64>,
        sigma: &Matrix3<f64>,
    ) -> Result<(Vector3<f64>, Matrix3<f64>), PrompError> {
        if sigma.iter().any(|v| !v.is_finite()) || (sigma - sigma.transpose()).abs().max() > 1e-9 * sigma.abs().max() {
            return Err(invalid!("Gaussian symmetrisation", "covariance {sigma:?} must be finite and symmetric"));
        }
        let j = self.jacobian(mu)?;
        let s = j * sigma * j.transpose();
        Ok((self.reflect_point(mu)?, 0.5 * (s + s.transpose())))
    }

    /// Plane (H, L) (§H.2, Algorithm 1); identity for curved surfaces (never called for them).
    fn plane_hl(&self) -> (Matrix3<f64>, Vector3<f64>) {
        match *self {
            Self::Plane { n, d } => {
                let n = Vector3::from(n);
                (Matrix3::identity() - 2.0 * n * n.transpose(), -2.0 * d * n)
            }
            _ => (Matrix3::identity(), Vector3::zeros()),
        }
    }
}

fn positive_radius(what: &str, r: f64) -> Result<(), PrompError> {
    if !(r > 0.0) || !r.is_finite() {
        return Err(invalid!("symmetry surface", "{what} radius = {r} must be positive and finite"));
    }
    Ok(())
}

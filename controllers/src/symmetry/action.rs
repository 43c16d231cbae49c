//! The action of Dih_n on a parameter vector (docs/methods.md §K.1, §K.3, §K.7). The vector holds one
//! block per slot (slot 0 first), every slot with the same [`Attribute`] list; g moves slot j's
//! block to slot `σ_g(j)` (`c P_{g⁻¹}`) and transforms it:
//! - [`Attribute::Scalar`]: unchanged (M_g = 1, §K.3 [choice]: averaged over the orbit);
//! - [`Attribute::PseudoScalar`]: times det M_g (e.g. a mount roll);
//! - [`Attribute::Vector`]: `M_g v`, planar vectors in the group's plane (rig coordinates);
//! - [`Attribute::Point`]: 3-D points in the world, `p ↦ o + R M̃_g Rᵀ (p − o)` with
//!   `M̃_g = blockdiag(M_g, 1)` and the rig frame (o, R) ([`RigFrame`]). On the weights of a
//!   normalised-basis ProMP (§H.1: Σᵢ bᵢ = 1, so a translation of every weight column translates
//!   the trajectory) this is §K.7's affine action `W ↦ A_g W + b_g 1ᵀ`.
//!
//! Multi-valued attributes are stored coordinate-major, like the ProMP weights (§H.1:
//! `w = [x₁…x_M, y₁…y_M, z₁…z_M]`).

use super::dihedral::{Dihedral, Element};
use super::error::{invalid, SymmetryError};
use crate::promp::Surface;
use nalgebra::{Matrix3, Vector3};

/// One attribute of a slot, with the number of values of its kind (e.g. M weight columns).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Attribute {
    Scalar(usize),
    PseudoScalar(usize),
    Vector(usize),
    Point(usize),
}

impl Attribute {
    fn len(self) -> usize {
        match self {
            Self::Scalar(c) | Self::PseudoScalar(c) => c,
            Self::Vector(c) => 2 * c,
            Self::Point(c) => 3 * c,
        }
    }
}

/// Where the group's plane sits in the world: origin o (the rig centre, on the rotation axis) and the
/// rig axes as the columns of a rotation R — rig x toward slot 0 (at angle 0, §K.1), rig z the axis
/// of the rotations.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct RigFrame {
    pub origin: Vector3<f64>,
    pub axes: Matrix3<f64>,
}

impl RigFrame {
    pub fn new(origin: Vector3<f64>, axes: Matrix3<f64>) -> Result<Self, SymmetryError> {
        let err = (axes.transpose() * axes - Matrix3::identity()).abs().max();
        if origin.iter().chain(axes.iter()).any(|v| !v.is_finite()) || err > 1e-9 || axes.determinant() < 0.0 {
            return Err(invalid!(
                "rig frame",
                "origin {origin:?}, axes {axes:?}: not a finite proper rotation (|RᵀR − I| = {err:e})"
            ));
        }
        Ok(Self { origin, axes })
    }

    /// The frame of a two-slot rig whose mirror s₁ is the plane `nᵀx + d = 0` (§K.7): rig x = n
    /// (toward arm 1, the §H.4 sign convention), rig z = the world vertical made orthogonal to n,
    /// origin = the point of the plane nearest `centre` (the rotation axis of r₁ passes through it).
    /// Then s₁ acts on a point exactly as the §H.2 reflection `Hx + L`.
    pub fn from_plane(plane: &Surface, centre: Vector3<f64>) -> Result<Self, SymmetryError> {
        let Surface::Plane { n, d } = *plane else {
            return Err(invalid!("rig frame", "{plane:?} is not a plane"));
        };
        plane.validate().map_err(|e| invalid!("rig frame", "{e}"))?;
        let x = Vector3::from(n);
        let z = Vector3::z() - x * x.z;
        if !(z.norm() > 1e-6) {
            return Err(invalid!("rig frame", "plane normal {n:?} is vertical: the plane is not a mirror of the rig"));
        }
        let z = z.normalize();
        let axes = Matrix3::from_columns(&[x, z.cross(&x), z]);
        Self::new(centre - (x.dot(&centre) + d) * x, axes)
    }
}

/// The action of one group on vectors of one layout.
#[derive(Clone, Debug)]
pub struct Action {
    group: Dihedral,
    attributes: Vec<Attribute>,
    frame: RigFrame,
    slot_len: usize,
}

impl Action {
    /// `attributes`: the layout of one slot (the same for every slot); `frame` places the [`Attribute::Point`]s.
    pub fn new(group: Dihedral, attributes: &[Attribute], frame: RigFrame) -> Result<Self, SymmetryError> {
        let slot_len: usize = attributes.iter().map(|a| a.len()).sum();
        if slot_len == 0 {
            return Err(invalid!("symmetry action", "attributes {attributes:?} hold no values"));
        }
        Ok(Self { group, attributes: attributes.to_vec(), frame, slot_len })
    }
    pub fn group(&self) -> &Dihedral {
        &self.group
    }
    /// Length of a parameter vector: n slots × the slot's values.
    pub fn dim(&self) -> usize {
        self.group.n() * self.slot_len
    }

    /// Checks a parameter vector's length and entries.
    pub fn check(&self, theta: &[f64]) -> Result<(), SymmetryError> {
        if theta.len() != self.dim() {
            return Err(invalid!(
                "symmetry action",
                "parameter vector has {} entries, {} expected",
                theta.len(),
                self.dim()
            ));
        }
        if let Some((i, v)) = theta.iter().enumerate().find(|(_, v)| !v.is_finite()) {
            return Err(invalid!("symmetry action", "parameter {i} = {v} is not finite"));
        }
        Ok(())
    }

    /// The world-frame map of a point, `p ↦ A p + b` (§K.7).
    pub fn point_map(&self, g: Element) -> (Matrix3<f64>, Vector3<f64>) {
        let m = self.group.matrix(g);
        let mt = Matrix3::new(m[(0, 0)], m[(0, 1)], 0.0, m[(1, 0)], m[(1, 1)], 0.0, 0.0, 0.0, 1.0);
        let (o, r) = (self.frame.origin, self.frame.axes);
        let a = r * mt * r.transpose();
        (a, o - a * o)
    }

    /// `out += weight · (g·θ)`; θ of length [`Action::dim`] (not checked here).
    pub fn accumulate(&self, g: Element, theta: &[f64], weight: f64, out: &mut [f64]) {
        if g == Element::IDENTITY {
            // Exact: R I Rᵀ of the frame is the identity only to round-off.
            out.iter_mut().zip(theta).for_each(|(y, x)| *y += weight * x);
            return;
        }
        let m = self.group.matrix(g);
        let det = self.group.det(g);
        let (a, b) = self.point_map(g);
        for j in 0..self.group.n() {
            let (src, dst) = (j * self.slot_len, self.group.slot(g, j) * self.slot_len);
            let mut off = 0;
            for &attr in &self.attributes {
                let (x, y) = (&theta[src + off..], &mut out[dst + off..]);
                match attr {
                    Attribute::Scalar(c) => (0..c).for_each(|i| y[i] += weight * x[i]),
                    Attribute::PseudoScalar(c) => (0..c).for_each(|i| y[i] += weight * det * x[i]),
                    Attribute::Vector(c) => {
                        for i in 0..c {
                            let (u, v) = (x[i], x[c + i]);
                            y[i] += weight * (m[(0, 0)] * u + m[(0, 1)] * v);
                            y[c + i] += weight * (m[(1, 0)] * u + m[(1, 1)] * v);
                        }
                    }
                    Attribute::Point(c) => {
                        for i in 0..c {
                            let p = a * Vector3::new(x[i], x[c + i], x[2 * c + i]) + b;
                            (0..3).for_each(|d| y[d * c + i] += weight * p[d]);
                        }
                    }
                }
                off += attr.len();
            }
        }
    }

    /// `g·θ`.
    pub fn apply(&self, g: Element, theta: &[f64]) -> Result<Vec<f64>, SymmetryError> {
        self.check(theta)?;
        self.group.check(g)?;
        let mut out = vec![0.0; theta.len()];
        self.accumulate(g, theta, 1.0, &mut out);
        Ok(out)
    }
}

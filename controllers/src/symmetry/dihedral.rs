//! The dihedral group Dih_n (docs/methods.md §K.1): `⟨r, s | rⁿ = s² = e, s r s⁻¹ = r⁻¹⟩`, r the
//! rotation by 2π/n, s₀ the reflection along the x-axis (y → −y). An element `(k, f)` is `r^k s₀^f`;
//! `(k₁,f₁)(k₂,f₂) = (k₁ + (−1)^{f₁} k₂ mod n, f₁ ⊕ f₂)`. Matrices `M_{r_k} = Rot(2πk/n)`,
//! `M_{s_k} = Rot(2πk/n) diag(1, −1)`; the n slots sit at angles 2πj/n and g sends slot j to
//! `σ_g(j) = k + (−1)^f j mod n`. n = 2 (the Klein four-group, the two-arm case) is allowed.

use super::error::{invalid, SymmetryError};
use nalgebra::Matrix2;
use serde::{Deserialize, Serialize};

/// `r^k s₀^f` of Dih_n: `reflection = false` is the rotation r_k, `true` the reflection s_k.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, PartialOrd, Ord, Serialize, Deserialize)]
pub struct Element {
    pub k: usize,
    pub reflection: bool,
}

impl Element {
    pub const IDENTITY: Self = Self { k: 0, reflection: false };
    pub fn rotation(k: usize) -> Self {
        Self { k, reflection: false }
    }
    pub fn reflection(k: usize) -> Self {
        Self { k, reflection: true }
    }
}

/// Dih_n, n ≥ 2 (2n elements).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub struct Dihedral {
    n: usize,
}

impl Dihedral {
    pub fn new(n: usize) -> Result<Self, SymmetryError> {
        if n < 2 {
            return Err(invalid!("dihedral group", "n = {n}: Dih_n needs n >= 2"));
        }
        Ok(Self { n })
    }
    pub fn n(&self) -> usize {
        self.n
    }
    pub fn order(&self) -> usize {
        2 * self.n
    }

    /// r₀ … r_{n−1}, then s₀ … s_{n−1}.
    pub fn elements(&self) -> Vec<Element> {
        (0..self.n).map(Element::rotation).chain((0..self.n).map(Element::reflection)).collect()
    }

    /// An element of this group (k < n), or an error naming it.
    pub fn check(&self, g: Element) -> Result<Element, SymmetryError> {
        if g.k >= self.n {
            return Err(invalid!("dihedral group", "element {g:?} has k = {} >= n = {}", g.k, self.n));
        }
        Ok(g)
    }

    /// `ab`: first b, then a (as maps).
    pub fn compose(&self, a: Element, b: Element) -> Element {
        let k = if a.reflection { a.k + self.n - b.k % self.n } else { a.k + b.k };
        Element { k: k % self.n, reflection: a.reflection ^ b.reflection }
    }

    pub fn inverse(&self, g: Element) -> Element {
        if g.reflection {
            g
        } else {
            Element::rotation((self.n - g.k % self.n) % self.n)
        }
    }

    /// `M_g` (§K.1).
    pub fn matrix(&self, g: Element) -> Matrix2<f64> {
        let a = 2.0 * std::f64::consts::PI * g.k as f64 / self.n as f64;
        let (s, c) = a.sin_cos();
        let rot = Matrix2::new(c, -s, s, c);
        if g.reflection {
            rot * Matrix2::new(1.0, 0.0, 0.0, -1.0)
        } else {
            rot
        }
    }

    /// det M_g: +1 for rotations, −1 for reflections (the factor of a pseudo-scalar, §K.3).
    pub fn det(&self, g: Element) -> f64 {
        if g.reflection {
            -1.0
        } else {
            1.0
        }
    }

    /// `σ_g(j) = k + (−1)^f j mod n`: the slot g sends slot j to (§K.1).
    pub fn slot(&self, g: Element, j: usize) -> usize {
        let j = j % self.n;
        (if g.reflection { g.k + self.n - j } else { g.k + j }) % self.n
    }
}

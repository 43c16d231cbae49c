//! The subgroups of Dih_n and their neighbour structure (docs/methods.md §K.2): cyclic
//! `H_d = ⟨r_d⟩` (d | n; H_n = {e} is the trivial group), reflections `K_i = ⟨s_i⟩` and dihedral
//! `H_{k,l} = ⟨r_k, s_l⟩` (k | n, 0 ≤ l < k ≤ n − 1): τ(n) + σ(n) subgroups in all. Neighbours
//! (§K.2, seed A.7): a subgroup itself and the subgroups one step above or below it in the Hasse
//! diagram (no subgroup strictly between).

use super::dihedral::{Dihedral, Element};
use super::error::{invalid, SymmetryError};
use serde::{Deserialize, Serialize};

/// Which family and generator a subgroup comes from (its name in §K.2).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub enum SubgroupKind {
    /// `H_d = ⟨r_d⟩`, d | n.
    Cyclic { d: usize },
    /// `K_i = ⟨s_i⟩`.
    Reflection { i: usize },
    /// `H_{k,l} = ⟨r_k, s_l⟩`, k | n, l < k < n.
    Dihedral { k: usize, l: usize },
}

/// A subgroup: its name and its elements, sorted (rotations first, by k).
#[derive(Clone, Debug, PartialEq, Eq, Serialize, Deserialize)]
pub struct Subgroup {
    pub kind: SubgroupKind,
    pub elements: Vec<Element>,
}

impl Subgroup {
    pub fn order(&self) -> usize {
        self.elements.len()
    }
    pub fn contains(&self, g: Element) -> bool {
        self.elements.binary_search(&g).is_ok()
    }
    /// A proper subgroup of `other`.
    pub fn is_proper_subgroup_of(&self, other: &Subgroup) -> bool {
        self.order() < other.order() && self.elements.iter().all(|&g| other.contains(g))
    }
    /// `§K.2` name: H_d, K_i, H_{k,l}.
    pub fn name(&self) -> String {
        match self.kind {
            SubgroupKind::Cyclic { d } => format!("H{d}"),
            SubgroupKind::Reflection { i } => format!("K{i}"),
            SubgroupKind::Dihedral { k, l } => format!("H{k},{l}"),
        }
    }
}

/// `{e, r_d, r_2d, …}` and, with a reflection s_l, `{s_l, s_{l+d}, …}`.
fn generated(group: &Dihedral, d: usize, reflection: Option<usize>) -> Vec<Element> {
    let n = group.n();
    let mut e: Vec<Element> = (0..n / d).map(|j| Element::rotation(j * d)).collect();
    if let Some(l) = reflection {
        e.extend((0..n / d).map(|j| Element::reflection((l + j * d) % n)));
    }
    e.sort();
    e
}

/// Every subgroup of `group`, in the order of §K.2: cyclic (d = n, the trivial group, first), then
/// reflections, then dihedral.
pub fn subgroups(group: &Dihedral) -> Vec<Subgroup> {
    let n = group.n();
    let divisors: Vec<usize> = (1..=n).filter(|&d| n.is_multiple_of(d)).collect();
    let mut out: Vec<Subgroup> = divisors
        .iter()
        .rev()
        .map(|&d| Subgroup { kind: SubgroupKind::Cyclic { d }, elements: generated(group, d, None) })
        .collect();
    out.extend(
        (0..n).map(|i| Subgroup { kind: SubgroupKind::Reflection { i }, elements: generated(group, n, Some(i)) }),
    );
    for &k in divisors.iter().rev().filter(|&&k| k < n) {
        out.extend(
            (0..k).map(|l| Subgroup { kind: SubgroupKind::Dihedral { k, l }, elements: generated(group, k, Some(l)) }),
        );
    }
    out
}

/// The subgroup called `name` (H2, K1, H1,0 …, as [`Subgroup::name`]).
pub fn by_name(group: &Dihedral, name: &str) -> Result<Subgroup, SymmetryError> {
    subgroups(group).into_iter().find(|s| s.name() == name).ok_or_else(|| {
        let names: Vec<String> = subgroups(group).iter().map(Subgroup::name).collect();
        invalid!("subgroup", "'{name}' is not a subgroup of Dih{}: expected one of {names:?}", group.n())
    })
}

/// The smallest subgroup containing `gens` (closure under composition; in a finite group that is
/// closed under inverses too).
pub fn closure(group: &Dihedral, gens: &[Element]) -> Vec<Element> {
    let mut set = vec![Element::IDENTITY];
    set.extend_from_slice(gens);
    set.sort();
    set.dedup();
    loop {
        let mut next = set.clone();
        for &a in &set {
            for &b in &set {
                next.push(group.compose(a, b));
            }
        }
        next.sort();
        next.dedup();
        if next.len() == set.len() {
            return set;
        }
        set = next;
    }
}

/// `h G h⁻¹` as one of `all` (None only if `all` is not the complete list of [`subgroups`]).
pub fn conjugate<'a>(group: &Dihedral, all: &'a [Subgroup], sub: &Subgroup, h: Element) -> Option<&'a Subgroup> {
    let mut e: Vec<Element> =
        sub.elements.iter().map(|&g| group.compose(group.compose(h, g), group.inverse(h))).collect();
    e.sort();
    all.iter().find(|s| s.elements == e)
}

/// Indices (into `all`) of the neighbours of `all[i]`: itself and the subgroups covering it or
/// covered by it in the Hasse diagram (§K.2). Itself first, then by index.
pub fn neighbours(all: &[Subgroup], i: usize) -> Vec<usize> {
    let covers = |a: &Subgroup, b: &Subgroup| {
        a.is_proper_subgroup_of(b) && !all.iter().any(|c| a.is_proper_subgroup_of(c) && c.is_proper_subgroup_of(b))
    };
    let mut out = vec![i];
    out.extend((0..all.len()).filter(|&j| j != i && (covers(&all[i], &all[j]) || covers(&all[j], &all[i]))));
    out
}

//! Soft-Symmetric Learning (docs/methods.md §K.7): REPS on the raw parameters θ = [w₁; w₂] as in
//! Double Learning, but every rollout executes `θ̃ = F_μ θ`, `F_μ = φ_G + μ(I − φ_G)` — SARD's middle
//! point between {e} (μ = 1, Double Learning) and G (μ = 0, every rollout G-symmetric). G is a
//! subgroup of Dih₂ acting on the two arms' ProMP weights through the rig frame of the symmetry plane
//! (§K.7: s₁ is the §H.2 mirror about the plane and swaps the arms).
//!
//! μ is fixed, or searched by SARD's schedule (§K.5, K = 3): levels μ ∈ {1, ⅔, ⅓, 0}, starting at
//! μ = 1 with V ≡ 0; after each iteration V(μ) ← the iteration's mean sample return and the next μ
//! is an ε-greedy move (ε = 0.1) among the current level and its neighbours (with negative returns an
//! unvisited level, V = 0, looks best and is tried first).

use controllers::numerics::Rng;
use controllers::promp::Surface;
use controllers::symmetry::{by_name, Action, Attribute, Dihedral, MiddlePoint, RigFrame, Subgroup};
use nalgebra::Vector3;
use serde::{Deserialize, Serialize};

/// SARD's levels with K = 3 intervals (§K.4: μ = 1 − j/K).
pub const LEVELS: [f64; 4] = [1.0, 2.0 / 3.0, 1.0 / 3.0, 0.0];
/// ε of the ε-greedy move (§K.5 [choice]: the seed does not give it).
pub const EPSILON_GREEDY: f64 = 0.1;
/// The default symmetry: K₁ = {e, s₁}, the bilateral mirror with the arms swapped (§K.7).
pub const DEFAULT_GROUP: &str = "K1";

/// The μ of an SSL run: the state carries it between steps.
#[derive(Clone, Debug, PartialEq, Serialize, Deserialize)]
pub struct SoftState {
    /// Subgroup of Dih₂ (H1, K0, K1, H1,0).
    pub group: String,
    /// "sard" (the schedule) or "fixed".
    pub schedule: String,
    /// μ of the current iteration.
    pub mu: f64,
    /// SARD: the level index of `mu` and V per level (None: not visited).
    pub level: usize,
    pub values: Vec<Option<f64>>,
    /// μ of every iteration so far.
    pub history: Vec<f64>,
}

impl SoftState {
    /// `mu`: "sard" or a number in [0, 1].
    pub fn new(group: &str, mu: &str) -> Result<Self, String> {
        let g = Dihedral::new(2).map_err(|e| e.to_string())?;
        by_name(&g, group).map_err(|e| format!("--group: {e}"))?;
        let (schedule, mu, level) = match mu {
            "sard" => ("sard", LEVELS[0], 0),
            _ => match mu.parse::<f64>() {
                Ok(v) if (0.0..=1.0).contains(&v) => ("fixed", v, 0),
                _ => return Err(format!("--mu {mu}: expected sard or a number in [0, 1]")),
            },
        };
        Ok(Self {
            group: group.into(),
            schedule: schedule.into(),
            mu,
            level,
            values: vec![None; LEVELS.len()],
            history: vec![],
        })
    }

    /// After an iteration at `self.mu` with mean sample return `mean_return`: record it and, for
    /// SARD, move ε-greedily (§K.5).
    pub fn step(&self, mean_return: f64, rng: &mut Rng) -> Self {
        let mut next = self.clone();
        next.history.push(self.mu);
        if self.schedule != "sard" {
            return next;
        }
        next.values[self.level] = Some(mean_return);
        let l = self.level;
        let mut nb = vec![l];
        nb.extend([l.checked_sub(1), (l + 1 < LEVELS.len()).then_some(l + 1)].into_iter().flatten());
        let pick = if rng.uniform() < EPSILON_GREEDY {
            nb[((rng.uniform() * nb.len() as f64) as usize).min(nb.len() - 1)]
        } else {
            let v = |i: usize| next.values[i].unwrap_or(0.0);
            // Ties go to the first listed (the current level).
            nb.iter().copied().fold(nb[0], |best, i| if v(i) > v(best) { i } else { best })
        };
        next.level = pick;
        next.mu = LEVELS[pick];
        next
    }
}

/// The executed parameters F_μ θ for one surface and one subgroup.
pub struct SoftPrior {
    action: Action,
    group: Subgroup,
    trivial: Subgroup,
}

impl SoftPrior {
    /// `m` basis functions per coordinate; `centre` the rig centre (the r₁ axis passes through it).
    pub fn new(group: &str, plane: &Surface, centre: Vector3<f64>, m: usize) -> Result<Self, String> {
        let g = Dihedral::new(2).map_err(|e| e.to_string())?;
        let frame = RigFrame::from_plane(plane, centre).map_err(|e| e.to_string())?;
        let action = Action::new(g, &[Attribute::Point(m)], frame).map_err(|e| e.to_string())?;
        let sub = |name: &str| by_name(&g, name).map_err(|e| e.to_string());
        // H₂ = ⟨r₂⟩ = {e} in Dih₂ (§K.2).
        Ok(Self { group: sub(group)?, trivial: sub("H2")?, action })
    }

    /// `F_μ θ` (§K.7).
    pub fn executed(&self, theta: &[f64], mu: f64) -> Result<Vec<f64>, String> {
        let f = MiddlePoint::new(&self.action, &self.trivial, &self.group, mu).map_err(|e| e.to_string())?;
        f.apply(theta).map_err(|e| e.to_string())
    }
}

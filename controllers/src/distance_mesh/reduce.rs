//! Complexity reduction: which edges to keep (docs/methods.md §J.5; seed §II-E, eq. 23–28).
//!
//! * (a) [`weight_removal_order`]: the fraction of edges with the largest time-averaged weight (§J.5 [choice]).
//! * (b) [`spring_removal_order`]: each edge a spring of stiffness `D_j = w_j/d̂_j²` along `a_j`
//!   (`D_j a_j a_jᵀ`, eq. 28; §J.5 [choice] reading of the garbled formula, so that `Σ ½ D_j s_j² = ½ c_cf`);
//!   a moving robot point i has the ellipsoid volume `v_i = sqrt(det((Σ_{j∋i} D_j + εI)⁻¹))` (26) and
//!   `c_r = Σ_t Σ_i v_i` (27) over the sampled times; greedy backward elimination removes the edge whose
//!   removal increases c_r the least (§J.5 [choice]).
//!
//! Both give a removal order of every unprotected edge, so one learned model serves any fraction
//! ([`kept`]): one subset for the whole motion, as in the seed.
//!
//! In both, the protected edges (hand–object, §J.5 [choice]) are always kept.

use nalgebra::{Matrix3, Vector3};

/// §J.5: `det(ΣD + εI)` with ε = 1e-9.
pub const EPSILON: f64 = 1e-9;

/// How many of `m` edges a fraction keeps (at least one).
pub fn keep_count(m: usize, fraction: f64) -> usize {
    ((fraction * m as f64).round() as usize).clamp(1, m)
}

/// The kept edges (ascending) for `fraction`, given a removal order of the unprotected edges (first
/// removed first): the last `keep − protected` of the order stay, with every protected edge.
pub fn kept(protected: &[bool], removal: &[usize], fraction: f64) -> Vec<usize> {
    let m = protected.len();
    let keep = keep_count(m, fraction).max(protected.iter().filter(|&&p| p).count());
    let mut alive = vec![true; m];
    for &j in removal.iter().take(m - keep) {
        alive[j] = false;
    }
    (0..m).filter(|&j| alive[j]).collect()
}

/// (a): the unprotected edges by increasing time-averaged weight (ties: higher index first).
pub fn weight_removal_order(mean_weight: &[f64], protected: &[bool]) -> Vec<usize> {
    let mut order: Vec<usize> = (0..mean_weight.len()).filter(|&j| !protected[j]).collect();
    order.sort_by(|&a, &b| mean_weight[a].total_cmp(&mean_weight[b]).then(b.cmp(&a)));
    order
}

/// What the spring criterion needs, per edge j and sampled time k.
pub struct Springs<'a> {
    pub edges: &'a [[usize; 2]],
    /// `stiffness[j][k] = w_j(t_k)/d̂_j(t_k)²`.
    pub stiffness: &'a [Vec<f64>],
    /// `direction[j][k] = a_j(t_k)` (from the medoid demonstration).
    pub direction: &'a [Vec<Vector3<f64>>],
    /// Points whose v_i counts (the moving robot points).
    pub counted: &'a [bool],
    pub protected: &'a [bool],
}

fn volume(s: &Matrix3<f64>) -> f64 {
    1.0 / (s + Matrix3::identity() * EPSILON).determinant().max(f64::MIN_POSITIVE).sqrt()
}

/// (b): greedy backward elimination of every unprotected edge; the removal order.
pub fn spring_removal_order(s: &Springs) -> Vec<usize> {
    let m = s.edges.len();
    let times = s.stiffness.first().map_or(0, |v| v.len());
    let n = s.counted.len();
    let spring = |j: usize, k: usize| {
        let a = s.direction[j][k];
        a * a.transpose() * s.stiffness[j][k]
    };
    // sum[i][k] = Σ_{j∋i} D_j at time k.
    let mut sum = vec![vec![Matrix3::zeros(); times]; n];
    for (j, &[a, b]) in s.edges.iter().enumerate() {
        for k in 0..times {
            let d = spring(j, k);
            sum[a][k] += d;
            sum[b][k] += d;
        }
    }
    let mut alive: Vec<bool> = s.protected.iter().map(|&p| !p).collect();
    let mut order = Vec::new();
    loop {
        let mut best: Option<(usize, f64)> = None;
        for j in (0..m).filter(|&j| alive[j]) {
            let mut increase = 0.0;
            for k in 0..times {
                let d = spring(j, k);
                for &i in &s.edges[j] {
                    if s.counted[i] {
                        increase += volume(&(sum[i][k] - d)) - volume(&sum[i][k]);
                    }
                }
            }
            if best.is_none_or(|(_, b)| increase < b) {
                best = Some((j, increase));
            }
        }
        let Some((j, _)) = best else { break };
        alive[j] = false;
        order.push(j);
        for k in 0..times {
            let d = spring(j, k);
            for &i in &s.edges[j] {
                sum[i][k] -= d;
            }
        }
    }
    order
}

//! Joint-space PD control with feed-forward and torque saturation: the baseline controller of
//! seed 002's comparison (gravity compensation arrives through the feed-forward term until the
//! nominal robot model provides it).

/// `τ = kp ∘ (q_ref − q) + kd ∘ (q̇_ref − q̇) + τ_ff`, element-wise, before saturation.
pub fn pd_torque<const N: usize>(
    kp: &[f64; N],
    kd: &[f64; N],
    q: &[f64; N],
    qd: &[f64; N],
    q_ref: &[f64; N],
    qd_ref: &[f64; N],
    tau_ff: &[f64; N],
) -> [f64; N] {
    std::array::from_fn(|i| kp[i] * (q_ref[i] - q[i]) + kd[i] * (qd_ref[i] - qd[i]) + tau_ff[i])
}

/// Symmetric torque saturation `|τᵢ| ≤ τ_maxᵢ` that remembers which joints are saturated, so that
/// a caller can report the start of each saturation episode exactly once.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct Saturation<const N: usize> {
    pub active: [bool; N],
}

impl<const N: usize> Default for Saturation<N> {
    fn default() -> Self {
        Self { active: [false; N] }
    }
}

impl<const N: usize> Saturation<N> {
    /// Clamps `tau` in place. Returns a mask of the joints whose saturation episode starts now.
    pub fn apply(&mut self, tau: &mut [f64; N], tau_max: &[f64; N]) -> [bool; N] {
        let mut started = [false; N];
        for i in 0..N {
            let limit = tau_max[i].abs();
            let saturated = tau[i].abs() > limit;
            if saturated {
                tau[i] = limit.copysign(tau[i]);
            }
            started[i] = saturated && !self.active[i];
            self.active[i] = saturated;
        }
        started
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn pd_law_matches_hand_computation() {
        let tau =
            pd_torque(&[2.0, 3.0], &[0.5, 0.1], &[0.1, -0.2], &[1.0, 0.0], &[0.3, 0.2], &[0.0, 2.0], &[1.0, -1.0]);
        let expected = [2.0 * 0.2 + -0.5 + 1.0, 3.0 * 0.4 + 0.1 * 2.0 - 1.0];
        for i in 0..2 {
            assert!((tau[i] - expected[i]).abs() < 1e-15, "{tau:?} vs {expected:?}");
        }
    }

    #[test]
    fn saturation_reports_each_episode_once() {
        let mut s = Saturation::<2>::default();
        let max = [1.0, 1.0];
        let mut t = [2.0, 0.5];
        assert_eq!(s.apply(&mut t, &max), [true, false]);
        assert_eq!(t, [1.0, 0.5]);
        let mut t = [-3.0, 0.5];
        assert_eq!(s.apply(&mut t, &max), [false, false], "still the same episode");
        assert_eq!(t, [-1.0, 0.5]);
        let mut t = [0.0, 0.0];
        assert_eq!(s.apply(&mut t, &max), [false, false]);
        let mut t = [5.0, 0.0];
        assert_eq!(s.apply(&mut t, &max), [true, false], "a new episode");
    }
}

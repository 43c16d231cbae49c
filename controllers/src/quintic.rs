//! A joint-space reference: the minimum-jerk quintic from `q_start` to `q_goal` over
//! `[t_start, t_start + duration]` (docs/methods.md §I.8), constant before and after — the reference the
//! WAM PD validation tracks, as a signal source for co-simulation scenarios.

/// The quintic's settings; [`Quintic::new`] checks them.
#[derive(Clone, Debug, PartialEq)]
pub struct Quintic<const N: usize> {
    pub q_start: [f64; N],
    pub q_goal: [f64; N],
    pub t_start: f64,
    pub duration: f64,
}

/// Position, velocity and acceleration of the reference at one time.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct JointReference<const N: usize> {
    pub q: [f64; N],
    pub qd: [f64; N],
    pub qdd: [f64; N],
}

#[derive(Debug, PartialEq, thiserror::Error)]
pub enum QuinticError {
    #[error("duration = {0} s must be finite and > 0")]
    Duration(f64),
    #[error("{name}[{index}] = {value} must be finite")]
    NotFinite { name: &'static str, index: usize, value: f64 },
}

impl<const N: usize> Quintic<N> {
    pub fn new(q_start: [f64; N], q_goal: [f64; N], t_start: f64, duration: f64) -> Result<Self, QuinticError> {
        if !(duration.is_finite() && duration > 0.0) {
            return Err(QuinticError::Duration(duration));
        }
        for (name, q) in [("q_start", &q_start), ("q_goal", &q_goal)] {
            if let Some(i) = q.iter().position(|x| !x.is_finite()) {
                return Err(QuinticError::NotFinite { name, index: i + 1, value: q[i] });
            }
        }
        Ok(Quintic { q_start, q_goal, t_start, duration })
    }

    /// The reference at time `t` (§I.8): q = q_start + s(u) Δq, u = (t − t_start) / duration clipped to
    /// [0, 1], s(u) = 10u³ − 15u⁴ + 6u⁵; q̇ = s'(u) Δq / duration, q̈ = s''(u) Δq / duration².
    pub fn at(&self, t: f64) -> JointReference<N> {
        let u = ((t - self.t_start) / self.duration).clamp(0.0, 1.0);
        let s = u * u * u * (10.0 - 15.0 * u + 6.0 * u * u);
        let ds = 30.0 * u * u * (1.0 - u) * (1.0 - u) / self.duration;
        let dds = 60.0 * u * (1.0 - u) * (1.0 - 2.0 * u) / (self.duration * self.duration);
        let dq: [f64; N] = std::array::from_fn(|i| self.q_goal[i] - self.q_start[i]);
        JointReference {
            q: std::array::from_fn(|i| self.q_start[i] + s * dq[i]),
            qd: std::array::from_fn(|i| ds * dq[i]),
            qdd: std::array::from_fn(|i| dds * dq[i]),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn example() -> Quintic<2> {
        Quintic::new([0.5, -1.0], [1.5, 2.0], 2.0, 3.0).unwrap()
    }

    #[test]
    fn it_rests_at_both_ends_and_passes_the_midpoint_halfway() {
        let q = example();
        for t in [-1.0, 2.0] {
            assert_eq!(q.at(t), JointReference { q: [0.5, -1.0], qd: [0.0; 2], qdd: [0.0; 2] });
        }
        for t in [5.0, 9.0] {
            assert_eq!(q.at(t), JointReference { q: [1.5, 2.0], qd: [0.0; 2], qdd: [0.0; 2] });
        }
        let mid = q.at(3.5); // s(1/2) = 1/2, s'(1/2) = 15/8 (peak velocity), s''(1/2) = 0
        assert!((mid.q[0] - 1.0).abs() < 1e-15 && (mid.q[1] - 0.5).abs() < 1e-15, "{mid:?}");
        assert!((mid.qd[0] - 15.0 / 8.0 / 3.0).abs() < 1e-15 && mid.qdd[0].abs() < 1e-15, "{mid:?}");
    }

    #[test]
    fn velocity_and_acceleration_are_the_derivatives_of_position() {
        let q = example();
        let h = 1e-6;
        for k in 1..30 {
            let t = 2.0 + 0.1 * k as f64;
            let (a, b, c) = (q.at(t - h), q.at(t), q.at(t + h));
            for i in 0..2 {
                let fd_v = (c.q[i] - a.q[i]) / (2.0 * h);
                let fd_a = (c.qd[i] - a.qd[i]) / (2.0 * h);
                // central differences, h = 1e-6: truncation ~h² |q'''| ≈ 1e-11, round-off ~1e-16/h = 1e-10
                assert!((fd_v - b.qd[i]).abs() < 1e-8, "t = {t}: {fd_v} vs {}", b.qd[i]);
                assert!((fd_a - b.qdd[i]).abs() < 1e-7, "t = {t}: {fd_a} vs {}", b.qdd[i]);
            }
        }
    }

    #[test]
    fn bad_settings_are_refused_by_name() {
        assert_eq!(Quintic::new([0.0], [1.0], 0.0, 0.0).unwrap_err(), QuinticError::Duration(0.0));
        let e = Quintic::new([0.0, f64::NAN], [1.0, 1.0], 0.0, 1.0).unwrap_err().to_string();
        assert!(e.contains("q_start[2]"), "{e}");
    }
}

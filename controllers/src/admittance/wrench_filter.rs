//! Critically damped second-order low-pass filter (two equal first-order stages) of the measured wrench, applied before the admittance (§F.1) and the
//! wrench compensation of the control law (§F.7).
//!
//! Why: the first-order admittance `B (ẏ_r − ẏ_d) + K (y_r − y_d) = F_e` passes the force straight
//! into the commanded velocity, `ẏ_r − ẏ_d = (F_e − K δ)/B`. White force noise of 0.5 N at 1 kHz
//! through B = 22 N s/m (K = 500 N/m, ζ = 1) is a 23 mm/s white velocity command, which the
//! finite-time law turns into torque saturation and a funnel breach (issue 5 robustness run). A force/
//! torque sensor's own filter (≈ 10 ms, docs/methods.md §E.5's simulation note) removes it, while a push
//! that lasts longer than a few τ is passed unchanged (the static deflection F/K is exact).
//! Why second order: the law differentiates the commanded velocity once more (the filtered α̇ of
//! §F.5, multiplied by M₀), so a first-order filter still leaves a white-like α̇ (measured once on the
//! perturbed WAM circle of experiments/admittance_robustness.py while choosing this filter, not kept as a
//! test: first order at τ = 10–100 ms left the second-half Cartesian RMSE at 7.5–9.7 mm against 3.4 mm
//! noise-free); two stages make the force's derivative smooth as well.
//!
//! Discretisation: each stage exact for a signal held over the step, `y⁺ = y + (1 − e^{−Δt/τ})(x − y)`,
//! τ the time constant of each stage (the pair's −3 dB point is at 0.64/(2π τ)); τ = 0 passes the
//! wrench through. The filter starts at the first sample it sees (no start-up
//! transient from an assumed zero wrench while a bottle already hangs at the flange).

use super::error::ConfigError;
use super::state::{Reader, StateError, Writer};
use crate::numerics::low_pass::LowPass;

#[derive(Clone, Copy, Debug, PartialEq)]
pub struct WrenchFilter {
    /// First stage.
    first: LowPass<6>,
    /// Second stage = the output.
    second: LowPass<6>,
}

impl WrenchFilter {
    /// `tau` [s] ≥ 0 (0 = off), `dt` [s] > 0 the control period.
    pub fn new(tau: f64, dt: f64) -> Result<Self, ConfigError> {
        if !(tau.is_finite() && tau >= 0.0) {
            return Err(ConfigError::WrenchFilterTau { tau });
        }
        if !(dt.is_finite() && dt > 0.0) {
            return Err(ConfigError::WrenchFilterDt { dt });
        }
        Ok(WrenchFilter { first: LowPass::new(tau, dt), second: LowPass::new(tau, dt) })
    }

    pub fn reset(&mut self) {
        self.first.reset();
        self.second.reset();
    }

    /// Filters one sample `[f; m]` and returns the filtered wrench.
    pub fn step(&mut self, x: &[f64; 6]) -> [f64; 6] {
        let y1 = *self.first.step(x);
        *self.second.step(&y1)
    }

    /// The last filtered wrench (zero before the first sample).
    pub fn value(&self) -> &[f64; 6] {
        self.second.value()
    }

    pub const STATE_LEN: usize = 13;

    pub fn save(&self, w: &mut Writer) -> Result<(), StateError> {
        w.put(self.first.value())?;
        w.put(self.second.value())?;
        w.put_bools(&[self.second.started()])
    }

    /// All-or-nothing: on error the filter is unchanged.
    pub fn load(&mut self, r: &mut Reader) -> Result<(), StateError> {
        let (mut y1, mut y) = ([0.0; 6], [0.0; 6]);
        let mut started = [false];
        r.get(&mut y1)?;
        r.get(&mut y)?;
        r.get_bools(&mut started)?;
        self.first.restore(y1, started[0]);
        self.second.restore(y, started[0]);
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn step_response_is_the_exact_second_order_response() {
        let (tau, dt) = (0.01, 0.001);
        let mut f = WrenchFilter::new(tau, dt).unwrap();
        f.step(&[0.0; 6]);
        let x = [10.0, -5.0, 1.0, 0.5, 0.0, -0.2];
        for k in 1..=50 {
            let y = f.step(&x);
            // Stage 1: y1_k = 1 − a^k (a = 1 − g); stage 2: y_k = a y_{k−1} + g y1_k, solved by
            // y_k = 1 − a^k (1 + k g) (check k = 1: g²). Continuous limit 1 − (1 + t/τ) e^{−t/τ}.
            let g = -(-dt / tau).exp_m1();
            let a = 1.0 - g;
            let frac = 1.0 - a.powi(k) * (1.0 + k as f64 * g);
            for j in 0..6 {
                assert!((y[j] - x[j] * frac).abs() < 1e-12 * (1.0 + x[j].abs()), "k {k} j {j}");
            }
        }
    }

    #[test]
    fn white_noise_variance_drops_as_predicted() {
        // Two-stage cascade, each AR(1) with pole a = 1 − g: for white input the output variance is
        // σ² g⁴ Σ_k (k + 1)² a^{2k} = σ² g⁴ (1 + a²) / (1 − a²)³.
        let (tau, dt) = (0.01, 0.001);
        let mut f = WrenchFilter::new(tau, dt).unwrap();
        let mut s: u64 = 0x9E3779B97F4A7C15;
        let mut uniform = || {
            s ^= s << 13;
            s ^= s >> 7;
            s ^= s << 17;
            (s >> 11) as f64 / (1u64 << 53) as f64
        };
        let (n, mut acc) = (400_000, 0.0);
        for k in 0..n {
            // Uniform on [−√3, √3]: unit variance.
            let x = (uniform() * 2.0 - 1.0) * 3f64.sqrt();
            let y = f.step(&[x, 0.0, 0.0, 0.0, 0.0, 0.0])[0];
            if k > 1000 {
                acc += y * y;
            }
        }
        let var = acc / (n - 1001) as f64;
        let g = -(-dt / tau).exp_m1();
        let a = 1.0 - g;
        let want = g.powi(4) * (1.0 + a * a) / (1.0 - a * a).powi(3);
        assert!((var / want - 1.0).abs() < 0.03, "variance {var} vs {want}");
    }

    #[test]
    fn zero_tau_passes_through_and_bad_tau_is_refused() {
        let mut f = WrenchFilter::new(0.0, 0.001).unwrap();
        f.step(&[1.0; 6]);
        assert_eq!(f.step(&[3.0; 6]), [3.0; 6]);
        for bad in [-1e-3, f64::NAN, f64::INFINITY] {
            let e = WrenchFilter::new(bad, 0.001).unwrap_err();
            assert!(matches!(e, ConfigError::WrenchFilterTau { tau } if tau.to_bits() == bad.to_bits()), "{e}");
        }
    }
}

//! First-order low-pass filter of a K-vector sampled at a fixed period, exact for a signal held over
//! each period: `y⁺ = y + g (x − y)`, `g = 1 − e^{−Δt/τ}` (τ = 0: g = 1, the signal passes through).
//! It starts at the first sample it sees, so a load already present at the start (a bottle at the
//! flange) makes no start-up transient. Used by the admittance's wrench filter (two stages, §F.1)
//! and the plant FMU's F/T sensor filter (docs/methods.md §I.7).

#[derive(Clone, Copy, Debug, PartialEq)]
pub struct LowPass<const K: usize> {
    gain: f64,
    y: [f64; K],
    started: bool,
}

impl<const K: usize> LowPass<K> {
    /// The gain of time constant `tau` ≥ 0 at period `dt` > 0 (the caller checks both).
    pub fn gain(tau: f64, dt: f64) -> f64 {
        if tau == 0.0 {
            1.0
        } else {
            -(-dt / tau).exp_m1()
        }
    }

    pub fn new(tau: f64, dt: f64) -> Self {
        LowPass { gain: Self::gain(tau, dt), y: [0.0; K], started: false }
    }

    pub fn reset(&mut self) {
        self.y = [0.0; K];
        self.started = false;
    }

    /// Filters one sample and returns the output.
    pub fn step(&mut self, x: &[f64; K]) -> &[f64; K] {
        if self.started {
            for (y, &xj) in self.y.iter_mut().zip(x) {
                *y += self.gain * (xj - *y);
            }
        } else {
            self.y = *x;
            self.started = true;
        }
        &self.y
    }

    /// The last output (zero before the first sample).
    pub fn value(&self) -> &[f64; K] {
        &self.y
    }

    pub fn started(&self) -> bool {
        self.started
    }

    /// Restores a saved output and started flag.
    pub fn restore(&mut self, y: [f64; K], started: bool) {
        self.y = y;
        self.started = started;
    }
}

#[cfg(test)]
mod tests {
    use super::LowPass;

    #[test]
    fn step_response_is_the_exact_first_order_response() {
        let (tau, dt) = (0.01, 0.001);
        let mut f = LowPass::<2>::new(tau, dt);
        f.step(&[0.0; 2]);
        let a = (-dt / tau).exp();
        for k in 1..=50 {
            let y = *f.step(&[3.0, -1.0]);
            // y_k = x (1 − a^k): the continuous response 1 − e^{−t/τ} at t = k Δt
            assert!((y[0] - 3.0 * (1.0 - a.powi(k))).abs() < 1e-13, "k {k}: {y:?}");
            assert!((y[1] + (1.0 - a.powi(k))).abs() < 1e-13, "k {k}: {y:?}");
        }
        let mut raw = LowPass::<1>::new(0.0, dt);
        raw.step(&[1.0]);
        assert_eq!(raw.step(&[5.0]), &[5.0]);
    }
}

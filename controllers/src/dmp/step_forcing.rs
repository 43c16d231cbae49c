//! The forcing term sampled at the three phase points of one RK4 step (start, midpoint, end:
//! `PhaseStep::x`), shared by every transformation system (docs/methods.md §A.2, §C, §D.1). The value at
//! the end of a step is reused as the start of the next one when the phase matches (saves one
//! evaluation per step); `invalidate` forgets it whenever the forcing or the state was replaced.

use super::forcing::Forcing;

#[derive(Clone, Debug)]
pub(crate) struct StepForcing<B> {
    pub f0: B,
    pub fm: B,
    pub f1: B,
    /// Phase at which `f1` was last evaluated.
    x1: f64,
}

impl<B: Clone + AsMut<[f64]>> StepForcing<B> {
    /// All three samples sized like `zero` (one value per dimension), nothing evaluated yet.
    pub fn new(zero: B) -> Self {
        Self { f0: zero.clone(), fm: zero.clone(), f1: zero, x1: f64::NAN }
    }

    pub fn invalidate(&mut self) {
        self.x1 = f64::NAN;
    }

    /// Only `f1 = f(x)` (an output refresh without a step).
    pub fn at<F: ?Sized + Forcing>(&mut self, forcing: &F, x: f64) {
        forcing.eval(x, self.f1.as_mut());
        self.x1 = x;
    }

    /// `f0, fm, f1` at the step's phases `x`.
    pub fn step<F: ?Sized + Forcing>(&mut self, forcing: &F, x: &[f64; 3]) {
        if self.x1 == x[0] {
            std::mem::swap(&mut self.f0, &mut self.f1);
        } else {
            forcing.eval(x[0], self.f0.as_mut());
        }
        forcing.eval(x[1], self.fm.as_mut());
        forcing.eval(x[2], self.f1.as_mut());
        self.x1 = x[2];
    }
}

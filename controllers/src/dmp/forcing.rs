//! The forcing term f(x) of a DMP (docs/methods.md §A.3, §B.2): the one interface between the DMP
//! dynamics and whatever learned it (RBF weights by locally weighted regression, or a GPR).
use crate::dmp::error::invalid;
use crate::dmp::error::DmpError;

/// The learned forcing term of a DMP with `dims()` dimensions, evaluated at phase `x`.
///
/// `eval` is called in the real-time step of an FMU: it must not allocate, lock or do I/O.
pub trait Forcing: Send + Sync + std::fmt::Debug {
    fn dims(&self) -> usize;
    /// Writes f(x) of every dimension into `out` (`out.len() == dims()`).
    fn eval(&self, x: f64, out: &mut [f64]);
}

/// Training data of a forcing term: `target[d][k]` is the wanted f of dimension d at phase
/// `phase[k]` (docs/methods.md §A.4 / §B.2: the f_target of all aligned demonstrations, stacked).
#[derive(Clone, Debug, Default, PartialEq)]
pub struct ForcingData {
    pub phase: Vec<f64>,
    pub target: Vec<Vec<f64>>,
}

impl ForcingData {
    pub fn dims(&self) -> usize {
        self.target.len()
    }

    /// Checks shapes and finiteness; messages say which dimension and sample is wrong.
    pub fn check(&self) -> Result<(), DmpError> {
        if self.phase.is_empty() {
            return Err(invalid!("forcing data", "no samples"));
        }
        if let Some(k) = self.phase.iter().position(|x| !x.is_finite()) {
            return Err(invalid!("forcing data", "phase[{k}] = {} is not finite", self.phase[k]));
        }
        for (d, t) in self.target.iter().enumerate() {
            if t.len() != self.phase.len() {
                return Err(invalid!(
                    "forcing data",
                    "dimension {d} has {} targets for {} phases",
                    t.len(),
                    self.phase.len()
                ));
            }
            if let Some(k) = t.iter().position(|x| !x.is_finite()) {
                return Err(invalid!("forcing data", "target[{d}][{k}] = {} is not finite", t[k]));
            }
        }
        Ok(())
    }
}

//! Flat f64 state export for FMU-state round trips (fmi2Get/SetFMUState, serialisation): each
//! component writes its fields in a fixed order into a caller-provided slice (no allocation) and
//! reads them back with validation. Booleans are 0.0/1.0, counters are exact integers in f64.

/// Why a state could not be saved or loaded.
#[derive(Clone, Copy, Debug, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum StateError {
    /// The slice has the wrong length (`expected` = `state_len()`).
    #[error("controller state: expected {expected} values, got {got}")]
    Length { expected: usize, got: usize },
    /// The header does not match this controller (format version or network capacity).
    #[error("controller state: header does not match this controller (version or RBF capacity)")]
    Header,
    /// A field is non-finite or out of its domain (`what` says which and why).
    #[error("controller state: {what}")]
    Invalid { what: &'static str },
}

pub struct Writer<'a> {
    buf: &'a mut [f64],
    pos: usize,
}

impl<'a> Writer<'a> {
    pub fn new(buf: &'a mut [f64]) -> Self {
        Writer { buf, pos: 0 }
    }
    pub fn put(&mut self, x: &[f64]) -> Result<(), StateError> {
        let end = self.pos + x.len();
        if end > self.buf.len() {
            return Err(StateError::Length { expected: end, got: self.buf.len() });
        }
        self.buf[self.pos..end].copy_from_slice(x);
        self.pos = end;
        Ok(())
    }
    pub fn put1(&mut self, x: f64) -> Result<(), StateError> {
        self.put(&[x])
    }
    pub fn put_bools(&mut self, b: &[bool]) -> Result<(), StateError> {
        for &v in b {
            self.put1(if v { 1.0 } else { 0.0 })?;
        }
        Ok(())
    }
    pub fn pos(&self) -> usize {
        self.pos
    }
}

pub struct Reader<'a> {
    buf: &'a [f64],
    pos: usize,
}

impl<'a> Reader<'a> {
    pub fn new(buf: &'a [f64]) -> Self {
        Reader { buf, pos: 0 }
    }
    /// Reads `x.len()` values; all must be finite.
    pub fn get(&mut self, x: &mut [f64]) -> Result<(), StateError> {
        let end = self.pos + x.len();
        if end > self.buf.len() {
            return Err(StateError::Length { expected: end, got: self.buf.len() });
        }
        x.copy_from_slice(&self.buf[self.pos..end]);
        self.pos = end;
        if x.iter().all(|v| v.is_finite()) {
            Ok(())
        } else {
            Err(StateError::Invalid { what: "non-finite value" })
        }
    }
    pub fn get1(&mut self) -> Result<f64, StateError> {
        let mut v = [0.0];
        self.get(&mut v)?;
        Ok(v[0])
    }
    pub fn get_bools(&mut self, b: &mut [bool]) -> Result<(), StateError> {
        for v in b.iter_mut() {
            let x = self.get1()?;
            if x != 0.0 && x != 1.0 {
                return Err(StateError::Invalid { what: "flag is neither 0 nor 1" });
            }
            *v = x == 1.0;
        }
        Ok(())
    }
    /// A non-negative integer stored as f64.
    pub fn get_count(&mut self) -> Result<u64, StateError> {
        let x = self.get1()?;
        if !(x >= 0.0 && x.fract() == 0.0 && x < 9.0e15) {
            return Err(StateError::Invalid { what: "counter is not a non-negative integer" });
        }
        Ok(x as u64)
    }
    pub fn pos(&self) -> usize {
        self.pos
    }
}

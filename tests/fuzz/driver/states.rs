//! The FMU-state calls of the [`Driver`]: get, set, free, serialize, deserialize, with live,
//! freed, foreign, truncated and bit-flipped states.

use super::*;

impl Driver<'_> {
    /// The FMU-state pointer `r` names, and the live snapshot it is (None: not a live one of this
    /// model). None overall: skip the call (nothing of that kind yet).
    /// `new_ok`: the call makes a new state from NULL (a Live with none yet is then NULL, else skipped).
    pub(super) fn state_ptr(&mut self, r: &StateRef, new_ok: bool) -> Option<(fmi2FMUstate, Option<usize>)> {
        let live = |d: &Self, p: usize| d.snaps.iter().position(|s| s.ptr == p);
        match r {
            StateRef::Live(k) if !self.snaps.is_empty() => {
                let i = *k as usize % self.snaps.len();
                Some((self.snaps[i].ptr as fmi2FMUstate, Some(i)))
            }
            StateRef::Live(_) if !new_ok => None,
            StateRef::Live(_) | StateRef::Null => Some((null_mut(), None)),
            StateRef::Freed(_) if self.freed_snaps.is_empty() => None,
            StateRef::Freed(k) => {
                let p = self.freed_snaps[*k as usize % self.freed_snaps.len()];
                if self.other_inst.as_ref().is_some_and(|o| o.1 as usize == p) {
                    return None; // the allocator gave it to the other model's state
                }
                Some((p as fmi2FMUstate, live(self, p)))
            }
            StateRef::OtherModel => match self.other_state() {
                Ok(p) => Some((p, None)),
                Err(_) => None,
            },
            StateRef::Foreign => Some((self.foreign.as_mut_ptr() as fmi2FMUstate, None)),
        }
    }

    /// A live FMU state of the other model (its instance made on first use).
    pub(super) fn other_state(&mut self) -> Result<fmi2FMUstate, String> {
        if self.other_inst.is_none() {
            let i = instantiate_raw(self.other, &valid_args(0))
                .ok_or_else(|| format!("the valid fmi2Instantiate of {} failed", self.other.name))?;
            let api = &self.other.lib.api;
            let mut st: fmi2FMUstate = null_mut();
            let mut n = 0usize;
            // SAFETY: a live instance; buffers of the announced sizes.
            let bytes = unsafe {
                assert_eq!((api.fmi2GetFMUstate)(i.c, &mut st), fmi2OK);
                assert_eq!((api.fmi2SerializedFMUstateSize)(i.c, st, &mut n), fmi2OK);
                let mut b = vec![0u8; n];
                assert_eq!((api.fmi2SerializeFMUstate)(i.c, st, b.as_mut_ptr() as *mut fmi2Byte, n), fmi2OK);
                b
            };
            self.other_inst = Some((i, st, bytes));
        }
        Ok(self.other_inst.as_ref().unwrap().1)
    }

    pub(super) fn get_fmu_state(&mut self, t: &Target, r: &StateRef) -> R {
        let Some(to) = self.to(t) else { return Ok(()) };
        // Overwriting another model's state object is this library's choice, not the standard's.
        let r = if matches!(r, StateRef::OtherModel) { &StateRef::Foreign } else { r };
        let Some((mut p, live)) = self.state_ptr(r, true) else { return Ok(()) };
        let given = p;
        let valid = given.is_null() || live.is_some();
        // SAFETY: the FMU checks the pointer it is given before using it.
        let s = unsafe { (self.api().fmi2GetFMUstate)(self.comp(&to), &mut p) };
        let legal = self.legal(&to, Func::FmuState);
        let known = self.state_of(&to);
        self.check(&to, Func::FmuState, "fmi2GetFMUstate", s, &[if valid { fmi2OK } else { fmi2Error }], None)?;
        if legal && s == fmi2OK {
            let k = known.unwrap();
            match live {
                Some(i) => {
                    if p != given {
                        return Err("fmi2GetFMUstate replaced the state object it was given".into());
                    }
                    self.snaps[i].k = k;
                }
                None => {
                    if p.is_null() {
                        return Err("fmi2GetFMUstate returned fmi2OK and no state".into());
                    }
                    self.freed_snaps.retain(|&f| f != p as usize);
                    self.snaps.push(Snap { ptr: p as usize, k });
                }
            }
        } else if p != given {
            return Err(format!("fmi2GetFMUstate returned {s} and changed the state pointer"));
        }
        Ok(())
    }

    pub(super) fn set_fmu_state(&mut self, t: &Target, r: &StateRef) -> R {
        let Some(to) = self.to(t) else { return Ok(()) };
        let Some((p, live)) = self.state_ptr(r, false) else { return Ok(()) };
        // SAFETY: the FMU checks the pointer before using it.
        let s = unsafe { (self.api().fmi2SetFMUstate)(self.comp(&to), p) };
        let restored = live.map(|i| self.snaps[i].k);
        let degraded = matches!(to, To::Slot(k) if self.slots[k].as_ref().unwrap().degraded);
        // A restore loads what the state's parameters name (robots, skills) from the resources.
        let ok: &[fmi2Status] = match (live, degraded) {
            (Some(_), false) => &[fmi2OK],
            (Some(_), true) => &[fmi2OK, fmi2Error],
            (None, _) => &[fmi2Error],
        };
        if self.legal(&to, Func::FmuState) && s == fmi2OK {
            self.stats.restores_ok += 1;
        }
        self.check(&to, Func::FmuState, "fmi2SetFMUstate", s, ok, restored)
    }

    pub(super) fn free_fmu_state(&mut self, t: &Target, r: &StateRef) -> R {
        let Some(to) = self.to(t) else { return Ok(()) };
        let r = if matches!(r, StateRef::OtherModel) { &StateRef::Foreign } else { r };
        let Some((mut p, live)) = self.state_ptr(r, false) else { return Ok(()) };
        let given = p;
        // SAFETY: the FMU checks the pointer before using it.
        let s = unsafe { (self.api().fmi2FreeFMUstate)(self.comp(&to), &mut p) };
        let legal = self.legal(&to, Func::FmuState);
        let ok = if given.is_null() || live.is_some() { fmi2OK } else { fmi2Error };
        self.check(&to, Func::FmuState, "fmi2FreeFMUstate", s, &[ok], None)?;
        if legal && s == fmi2OK {
            if !p.is_null() {
                return Err("fmi2FreeFMUstate did not set the pointer to NULL".into());
            }
            if let Some(i) = live {
                self.snaps.remove(i);
                self.freed_snaps.push(given as usize);
            }
        }
        Ok(())
    }

    pub(super) fn serialize(&mut self, t: &Target, r: &StateRef, delta: i8) -> R {
        let Some(to) = self.to(t) else { return Ok(()) };
        let Some((p, live)) = self.state_ptr(r, false) else { return Ok(()) };
        let c = self.comp(&to);
        // The size an importer asks for first (only where the call is allowed and the state live).
        let mut size = 0usize;
        if self.legal(&to, Func::FmuState) && live.is_some() {
            // SAFETY: a live state of this library.
            let s = unsafe { (self.api().fmi2SerializedFMUstateSize)(c, p, &mut size) };
            self.check(&to, Func::FmuState, "fmi2SerializedFMUstateSize", s, &[fmi2OK], None)?;
        } else {
            size = 256;
        }
        let n = (size as i64 + delta as i64).max(0) as usize;
        let mut buf = vec![0xa5u8; n + 16];
        // SAFETY: `buf` holds n (+16 guard) writable bytes.
        let s = unsafe { (self.api().fmi2SerializeFMUstate)(c, p, buf.as_mut_ptr() as *mut fmi2Byte, n) };
        let legal = self.legal(&to, Func::FmuState);
        let ok = if n < size && live.is_some() { &[fmi2Error] } else { state_outcome(r, live) };
        self.check(&to, Func::FmuState, &format!("fmi2SerializeFMUstate({n} of {size} bytes)"), s, ok, None)?;
        if buf[n..].iter().any(|&b| b != 0xa5) {
            return Err(format!("fmi2SerializeFMUstate wrote past the {n} bytes it was given"));
        }
        if let (true, true, Some(i)) = (legal, s == fmi2OK, live) {
            buf.truncate(size);
            self.saved.push((buf, self.snaps[i].k));
        }
        Ok(())
    }

    pub(super) fn deserialize(&mut self, t: &Target, b: &Bytes, r: &StateRef) -> R {
        let Some(to) = self.to(t) else { return Ok(()) };
        let r = if matches!(r, StateRef::OtherModel) { &StateRef::Foreign } else { r };
        let pick = |d: &Self, k: &u8| (!d.saved.is_empty()).then(|| d.saved[*k as usize % d.saved.len()].clone());
        let (data, known): (Option<Vec<u8>>, Option<Known>) = match b {
            Bytes::Saved(k) => match pick(self, k) {
                Some((d, k)) => (Some(d), Some(k)),
                None => return Ok(()),
            },
            Bytes::Truncated(k, n) => match pick(self, k) {
                Some((d, _)) => {
                    let n = *n as usize % d.len();
                    (Some(d[..n].to_vec()), None)
                }
                None => return Ok(()),
            },
            Bytes::Flipped(k, bit) => match pick(self, k) {
                Some((mut d, _)) => {
                    let bit = *bit as usize % (8 * d.len());
                    d[bit / 8] ^= 1 << (bit % 8);
                    (Some(d), None)
                }
                None => return Ok(()),
            },
            Bytes::OtherModel => match self.other_state() {
                Ok(_) => (Some(self.other_inst.as_ref().unwrap().2.clone()), None),
                Err(e) => return Err(e),
            },
            Bytes::Random(d) => (Some(d.clone()), None),
            Bytes::Empty => (Some(Vec::new()), None),
            Bytes::Null => (None, None),
        };
        let Some((mut p, live)) = self.state_ptr(r, true) else { return Ok(()) };
        let given = p;
        let (ptr, n) = match &data {
            Some(d) => (d.as_ptr(), d.len()),
            None => (null(), 100),
        };
        // SAFETY: `ptr` holds n bytes (or is NULL, which the FMU must refuse); the FMU checks `p`.
        let s = unsafe { (self.api().fmi2DeSerializeFMUstate)(self.comp(&to), ptr as *const fmi2Byte, n, &mut p) };
        let legal = self.legal(&to, Func::FmuState);
        let ok = if known.is_some() && (given.is_null() || live.is_some()) { fmi2OK } else { fmi2Error };
        self.check(&to, Func::FmuState, &format!("fmi2DeSerializeFMUstate({n} bytes)"), s, &[ok], None)?;
        if legal && s == fmi2OK {
            let k = known.unwrap();
            match live {
                Some(i) => self.snaps[i].k = k,
                None => {
                    self.freed_snaps.retain(|&f| f != p as usize);
                    self.snaps.push(Snap { ptr: p as usize, k });
                }
            }
        }
        Ok(())
    }
}

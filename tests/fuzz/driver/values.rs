//! The value calls of the [`Driver`]: fmi2Get*/fmi2Set* with valid and invalid value references,
//! NULL arrays, and NaN/±inf/huge/denormal numbers.

use super::*;

impl Driver<'_> {
    pub(super) fn get(&mut self, t: &Target, ty: VarType, v: &[Vr], null_value: bool) -> R {
        let Some(to) = self.to(t) else { return Ok(()) };
        let vrs: Vec<u32> = v.iter().map(|v| self.vr(ty, v, None)).collect();
        let valid = (!null_value || vrs.is_empty()) && vrs.iter().all(|&r| self.m.var(ty, r).is_some());
        let c = self.comp(&to);
        let n = vrs.len();
        let api = self.api();
        let mut reals = vec![f64::NAN; n];
        let mut ints = vec![i32::MIN; n];
        let mut strs: Vec<fmi2String> = vec![null(); n];
        // SAFETY: arrays of n elements (or NULL, which the FMU must refuse).
        let (s, what) = unsafe {
            match ty {
                VarType::Real => {
                    let p = if null_value { null_mut() } else { reals.as_mut_ptr() };
                    ((api.fmi2GetReal)(c, vrs.as_ptr(), n, p), "fmi2GetReal")
                }
                VarType::Integer => {
                    let p = if null_value { null_mut() } else { ints.as_mut_ptr() };
                    ((api.fmi2GetInteger)(c, vrs.as_ptr(), n, p), "fmi2GetInteger")
                }
                VarType::Boolean => {
                    let p = if null_value { null_mut() } else { ints.as_mut_ptr() };
                    ((api.fmi2GetBoolean)(c, vrs.as_ptr(), n, p), "fmi2GetBoolean")
                }
                VarType::String => {
                    let p = if null_value { null_mut() } else { strs.as_mut_ptr() };
                    ((api.fmi2GetString)(c, vrs.as_ptr(), n, p), "fmi2GetString")
                }
            }
        };
        let legal = self.legal(&to, Func::GetValue);
        // In initialization and step mode a getter evaluates the outputs first (what was set since),
        // which can fail: the README's "parameters are checked where they are used".
        let evaluates = self.state_of(&to).is_some_and(|k| matches!(k.st, St::InitializationMode | St::StepComplete));
        let ok: &[fmi2Status] = match (valid, evaluates) {
            (true, false) => &[fmi2OK, fmi2Warning],
            (true, true) => &[fmi2OK, fmi2Warning, fmi2Error],
            (false, _) => &[fmi2Error],
        };
        self.check(&to, Func::GetValue, what, s, ok, None)?;
        if legal && s <= fmi2Warning {
            if ty == VarType::Boolean && ints.iter().any(|&b| b != fmi2True && b != fmi2False) {
                return Err(format!("fmi2GetBoolean returned {ints:?}: not fmi2True/fmi2False"));
            }
            for (k, p) in strs.iter().enumerate().filter(|_| ty == VarType::String) {
                if p.is_null() {
                    return Err(format!("fmi2GetString returned NULL for value reference {}", vrs[k]));
                }
                // SAFETY: the FMU returned it as a NUL-terminated string (read to catch a bad one).
                let _ = unsafe { CStr::from_ptr(*p) }.to_bytes().len();
            }
        }
        Ok(())
    }

    pub(super) fn set_numbers(&mut self, t: &Target, ty: VarType, pairs: &[(Vr, Num)], null_value: bool) -> R {
        let Some(to) = self.to(t) else { return Ok(()) };
        let st = self.state_of(&to).map(|k| k.st);
        let mut valid = !null_value || pairs.is_empty();
        let mut vrs = Vec::new();
        let mut xs = Vec::new();
        for (v, x) in pairs {
            let r = self.vr(ty, v, st);
            let var = self.m.var(ty, r);
            let start = var.and_then(|v| v.start_f64()).unwrap_or(0.0);
            let (lo, hi) = var.map_or((f64::MIN, f64::MAX), |v| (v.min.unwrap_or(f64::MIN), v.max.unwrap_or(f64::MAX)));
            let (lo, hi) =
                if ty == VarType::Integer { (lo.max(i32::MIN as f64), hi.min(i32::MAX as f64)) } else { (lo, hi) };
            let near = |u: f64| start + u * (1.0 + start.abs());
            let value = match x {
                Num::Start => start,
                Num::Min => lo,
                Num::Max => hi,
                Num::Near(u) => near(*u),
                Num::NearIn(u) => near(*u).clamp(lo, hi),
                Num::Within(u) if (hi - lo).is_finite() => lo + u * (hi - lo),
                Num::Within(u) => near(*u),
                Num::Raw(y) => *y,
            };
            // What an fmi2Integer of it is (saturating, NaN → 0): that is what the FMU receives.
            let value = if ty == VarType::Integer { value.round() as i32 as f64 } else { value };
            valid &= var.is_some_and(|v| st.is_some_and(|st| settable(v, st)))
                && value.is_finite()
                && value >= lo
                && value <= hi;
            vrs.push(r);
            xs.push(value);
        }
        let c = self.comp(&to);
        let n = vrs.len();
        let ints: Vec<i32> = xs.iter().map(|&x| x as i32).collect();
        // SAFETY: arrays of n elements (or a NULL value array, which the FMU must refuse).
        let (s, what) = unsafe {
            if ty == VarType::Real {
                let p = if null_value { null() } else { xs.as_ptr() };
                ((self.api().fmi2SetReal)(c, vrs.as_ptr(), n, p), "fmi2SetReal")
            } else {
                let p = if null_value { null() } else { ints.as_ptr() };
                ((self.api().fmi2SetInteger)(c, vrs.as_ptr(), n, p), "fmi2SetInteger")
            }
        };
        let what = format!("{what}({:?})", vrs.iter().zip(&xs).collect::<Vec<_>>());
        self.check(&to, Func::SetValue, &what, s, &[if valid { fmi2OK } else { fmi2Error }], None)
    }

    pub(super) fn set_boolean(&mut self, t: &Target, pairs: &[(Vr, i32)], null_value: bool) -> R {
        let Some(to) = self.to(t) else { return Ok(()) };
        let st = self.state_of(&to).map(|k| k.st);
        let vrs: Vec<u32> = pairs.iter().map(|(v, _)| self.vr(VarType::Boolean, v, st)).collect();
        let xs: Vec<i32> = pairs.iter().map(|p| p.1).collect();
        let valid = (!null_value || pairs.is_empty())
            && vrs
                .iter()
                .all(|&r| self.m.var(VarType::Boolean, r).is_some_and(|v| st.is_some_and(|st| settable(v, st))));
        let p = if null_value { null() } else { xs.as_ptr() };
        // SAFETY: arrays of n elements (or NULL).
        let s = unsafe { (self.api().fmi2SetBoolean)(self.comp(&to), vrs.as_ptr(), vrs.len(), p) };
        let what = format!("fmi2SetBoolean({:?})", vrs.iter().zip(&xs).collect::<Vec<_>>());
        self.check(&to, Func::SetValue, &what, s, &[if valid { fmi2OK } else { fmi2Error }], None)
    }

    pub(super) fn set_string(&mut self, t: &Target, pairs: &[(Vr, Text)], null_value: bool) -> R {
        let Some(to) = self.to(t) else { return Ok(()) };
        let st = self.state_of(&to).map(|k| k.st);
        let mut valid = !null_value || pairs.is_empty();
        let mut vrs = Vec::new();
        let mut strings: Vec<Option<CString>> = Vec::new();
        for (v, x) in pairs {
            let r = self.vr(VarType::String, v, st);
            let var = self.m.var(VarType::String, r);
            let s = match x {
                Text::Start => Some(var.and_then(|v| v.start.clone()).unwrap_or_default().into_bytes()),
                Text::Known(k) => Some(KNOWN_TEXT[*k as usize % KNOWN_TEXT.len()].as_bytes().to_vec()),
                Text::Bytes(b) => Some(b.clone()),
                Text::Null => None,
            };
            valid &= s.is_some() && var.is_some_and(|v| st.is_some_and(|st| settable(v, st)));
            vrs.push(r);
            strings.push(s.map(|s| CString::new(s).unwrap()));
        }
        let ptrs: Vec<fmi2String> = strings.iter().map(|s| s.as_ref().map_or(null(), |s| s.as_ptr())).collect();
        let p = if null_value { null() } else { ptrs.as_ptr() };
        // SAFETY: arrays of n elements (or NULL), strings NUL-terminated or NULL.
        let s = unsafe { (self.api().fmi2SetString)(self.comp(&to), vrs.as_ptr(), vrs.len(), p) };
        let what = format!("fmi2SetString({:?})", vrs.iter().zip(&strings).collect::<Vec<_>>());
        self.check(&to, Func::SetValue, &what, s, &[if valid { fmi2OK } else { fmi2Error }], None)
    }
}

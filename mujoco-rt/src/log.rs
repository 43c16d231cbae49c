//! MuJoCo's log messages go here instead of stdout and MUJOCO_LOG.TXT. Warnings (such as "Nan, Inf or
//! huge value in QACC") go to a thread-local buffer: the caller that just stepped reads the last one
//! and puts it into its own error message. The buffer is fixed-size, so the handler never allocates.
//! Errors (`mju_error`: an arena overflow, an allocation failure) do not return to MuJoCo — its code
//! after them assumes they never do — so the handler prints them to stderr and aborts the process, as
//! MuJoCo's own handler ends it.

use crate::abi;
use std::cell::RefCell;
use std::ffi::c_void;

const CAPACITY: usize = 512;

thread_local! {
    static LAST: RefCell<([u8; CAPACITY], usize)> = const { RefCell::new(([0; CAPACITY], 0)) };
}

/// `mjfLogHandler`: copies the subject of the message (NUL-terminated, at most 1024 bytes).
pub(crate) unsafe extern "C" fn handler(msg: *const c_void) {
    if msg.is_null() {
        return;
    }
    let level = std::ptr::read(msg.cast::<u8>().add(abi::LOG_LEVEL).cast::<i32>());
    let subject = msg.cast::<u8>().add(abi::LOG_SUBJECT);
    let mut n = 0;
    while n < abi::LOG_SUBJECT_LEN && *subject.add(n) != 0 {
        n += 1;
    }
    let text = std::slice::from_raw_parts(subject, n);
    if level >= abi::LOG_ERROR {
        use std::io::Write;
        let mut err = std::io::stderr().lock();
        let _ = err.write_all(b"MuJoCo fatal error (the process ends, as MuJoCo's errors do not return): ");
        let _ = err.write_all(text);
        let _ = err.write_all(b"\n");
        std::process::abort();
    }
    if level != abi::LOG_WARNING {
        return;
    }
    let _ = LAST.try_with(|cell| {
        if let Ok(mut last) = cell.try_borrow_mut() {
            let k = text.len().min(CAPACITY);
            last.0[..k].copy_from_slice(&text[..k]);
            last.1 = k;
        }
    });
}

/// The last warning MuJoCo logged on this thread since the last [`take`] (empty if none).
pub fn take() -> String {
    LAST.with(|cell| {
        let mut last = cell.borrow_mut();
        let text = String::from_utf8_lossy(&last.0[..last.1]).trim().to_string();
        last.1 = 0;
        text
    })
}

/// Forgets the last warning (no allocation: before a step, so that a stale message is never reported).
pub fn clear() {
    let _ = LAST.try_with(|cell| {
        if let Ok(mut last) = cell.try_borrow_mut() {
            last.1 = 0;
        }
    });
}

//! The logger side of the importer: a per-instance, thread-safe record of every message the FMU
//! sends through `fmi2CallbackLogger` (formatted by the C shim in `csrc/logger.c`).

use crate::ffi::fmi2Status;
use std::ffi::CStr;
use std::os::raw::{c_char, c_int, c_void};
use std::sync::atomic::{AtomicBool, AtomicUsize, Ordering};
use std::sync::Mutex;

/// One message received by the logger callback.
#[derive(Clone, Debug, PartialEq)]
pub struct LogRecord {
    pub instance: String,
    pub status: fmi2Status,
    pub category: String,
    pub message: String,
}

impl std::fmt::Display for LogRecord {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(f, "[{}] {} ({}): {}", self.instance, crate::status_name(self.status), self.category, self.message)
    }
}

/// The buffer behind one instance's `componentEnvironment`.
///
/// With `record` off (see [`LogBuffer::set_recording`]) the callback only counts messages per
/// status, without allocating: the zero-allocation test relies on that.
pub struct LogBuffer {
    records: Mutex<Vec<LogRecord>>,
    counts: [AtomicUsize; 6],
    other_count: AtomicUsize,
    record: AtomicBool,
    echo: AtomicBool,
    step_finished: AtomicUsize,
}

impl Default for LogBuffer {
    fn default() -> Self {
        LogBuffer {
            records: Mutex::new(Vec::new()),
            counts: Default::default(),
            other_count: AtomicUsize::new(0),
            record: AtomicBool::new(true),
            echo: AtomicBool::new(std::env::var_os("IMPORTER_ECHO_LOG").is_some()),
            step_finished: AtomicUsize::new(0),
        }
    }
}

impl LogBuffer {
    pub fn new() -> Self {
        Self::default()
    }
    /// Store messages (default) or only count them (no allocation in the callback).
    pub fn set_recording(&self, on: bool) {
        self.record.store(on, Ordering::SeqCst);
    }
    /// Also print every message to stderr (also enabled by the environment variable IMPORTER_ECHO_LOG).
    pub fn set_echo(&self, on: bool) {
        self.echo.store(on, Ordering::SeqCst);
    }
    /// A copy of every recorded message so far.
    pub fn records(&self) -> Vec<LogRecord> {
        self.records.lock().unwrap_or_else(|e| e.into_inner()).clone()
    }
    /// Remove and return every recorded message.
    pub fn take(&self) -> Vec<LogRecord> {
        std::mem::take(&mut *self.records.lock().unwrap_or_else(|e| e.into_inner()))
    }
    pub fn clear(&self) {
        self.take();
    }
    /// Number of messages received with this status (counted also when not recording).
    pub fn count(&self, status: fmi2Status) -> usize {
        match usize::try_from(status) {
            Ok(i) if i < 6 => self.counts[i].load(Ordering::SeqCst),
            _ => self.other_count.load(Ordering::SeqCst),
        }
    }
    /// Number of messages received in total (counted also when not recording).
    pub fn total(&self) -> usize {
        self.counts.iter().map(|c| c.load(Ordering::SeqCst)).sum::<usize>() + self.other_count.load(Ordering::SeqCst)
    }
    pub fn step_finished_calls(&self) -> usize {
        self.step_finished.load(Ordering::SeqCst)
    }
    /// All recorded messages, one per line (for assertion messages).
    pub fn dump(&self) -> String {
        let recs = self.records();
        if recs.is_empty() {
            return "(no log messages)".to_string();
        }
        recs.iter().map(|r| r.to_string()).collect::<Vec<_>>().join("\n")
    }
    /// Recorded messages with `status` whose text contains every needle (case-insensitive).
    pub fn find(&self, status: Option<fmi2Status>, needles: &[&str]) -> Vec<LogRecord> {
        let needles: Vec<String> = needles.iter().map(|n| n.to_lowercase()).collect();
        self.records()
            .into_iter()
            .filter(|r| status.is_none_or(|s| r.status == s))
            .filter(|r| {
                let m = r.message.to_lowercase();
                needles.iter().all(|n| m.contains(n.as_str()))
            })
            .collect()
    }

    fn push(&self, instance: *const c_char, status: c_int, category: *const c_char, text: &[u8]) {
        match usize::try_from(status) {
            Ok(i) if i < 6 => self.counts[i].fetch_add(1, Ordering::SeqCst),
            _ => self.other_count.fetch_add(1, Ordering::SeqCst),
        };
        let echo = self.echo.load(Ordering::Relaxed);
        if !self.record.load(Ordering::Relaxed) && !echo {
            return;
        }
        let cstr = |p: *const c_char| {
            if p.is_null() {
                "(null)".to_string()
            } else {
                unsafe { CStr::from_ptr(p) }.to_string_lossy().into_owned()
            }
        };
        let rec = LogRecord {
            instance: cstr(instance),
            status,
            category: cstr(category),
            message: String::from_utf8_lossy(text).into_owned(),
        };
        if echo {
            eprintln!("fmu log: {rec}");
        }
        if self.record.load(Ordering::Relaxed) {
            self.records.lock().unwrap_or_else(|e| e.into_inner()).push(rec);
        }
    }
}

extern "C" {
    /// The variadic `fmi2CallbackLogger`, defined in csrc/logger.c.
    pub fn importer_logger(
        env: *mut c_void,
        instance_name: *const c_char,
        status: c_int,
        category: *const c_char,
        message: *const c_char,
        ...
    );
    pub fn importer_step_finished(env: *mut c_void, status: c_int);
}

/// Called by the C shim with the formatted text.
///
/// # Safety
/// `env` is null or a live `*const LogBuffer`; the strings are null or NUL-terminated; `text`
/// points to `len` readable bytes.
#[no_mangle]
pub unsafe extern "C" fn importer_log_record(
    env: *mut c_void,
    instance_name: *const c_char,
    status: c_int,
    category: *const c_char,
    text: *const c_char,
    len: usize,
) {
    let _ = std::panic::catch_unwind(|| {
        if env.is_null() {
            eprintln!("importer: logger called with a null componentEnvironment");
            return;
        }
        let buf = &*(env as *const LogBuffer);
        let bytes: &[u8] =
            if text.is_null() { b"(null message)" } else { std::slice::from_raw_parts(text as *const u8, len) };
        buf.push(instance_name, status, category, bytes);
    });
}

/// # Safety
/// `env` is null or a live `*const LogBuffer`.
#[no_mangle]
pub unsafe extern "C" fn importer_step_finished_record(env: *mut c_void, _status: c_int) {
    if !env.is_null() {
        (*(env as *const LogBuffer)).step_finished.fetch_add(1, Ordering::SeqCst);
    }
}

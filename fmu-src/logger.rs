//! Logging through the importer's `fmi2CallbackLogger`, without allocating.
//!
//! Messages are formatted into a fixed stack buffer with every `%` doubled and passed as the
//! format string itself, with no variadic arguments: a printf-style logger prints the text
//! exactly, and a logger that ignores the varargs (ctypes-based importers) prints it too, where a
//! `"%s"` format would leave it printing "%s". Only categories declared in the
//! modelDescription are used. Errors and fatal errors are always reported (an importer must learn
//! why a call failed); warnings and events only when enabled by `loggingOn` / `fmi2SetDebugLogging`.

use crate::types::*;
use std::ffi::{c_char, CString};
use std::fmt::{self, Write};

/// The categories the runtime logs under (each must be declared; build.rs checks that).
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Category {
    Events,
    Warning,
    Discard,
    Error,
    Fatal,
}

impl Category {
    fn name(self) -> &'static [u8] {
        match self {
            Category::Events => b"logEvents\0",
            Category::Warning => b"logStatusWarning\0",
            Category::Discard => b"logStatusDiscard\0",
            Category::Error => b"logStatusError\0",
            Category::Fatal => b"logStatusFatal\0",
        }
    }
    fn declared_name(self) -> &'static str {
        let n = self.name();
        std::str::from_utf8(&n[..n.len() - 1]).unwrap()
    }
    fn status(self) -> fmi2Status {
        match self {
            Category::Events => fmi2OK,
            Category::Warning => fmi2Warning,
            Category::Discard => fmi2Discard,
            Category::Error => fmi2Error,
            Category::Fatal => fmi2Fatal,
        }
    }
}

/// Formats into a fixed buffer as a printf format that prints the text verbatim (`%` → `%%`,
/// NUL → `?`), truncating on a character boundary rather than allocating.
pub struct StackText {
    buf: [u8; 2048],
    len: usize,
}

impl StackText {
    pub fn new() -> Self {
        Self { buf: [0; 2048], len: 0 }
    }
    #[cfg(test)]
    pub fn as_str(&self) -> &str {
        std::str::from_utf8(&self.buf[..self.len]).unwrap()
    }
    fn c_str(&mut self) -> *const c_char {
        let end = self.len.min(self.buf.len() - 1);
        self.buf[end] = 0;
        self.buf.as_ptr() as *const c_char
    }
}

impl Default for StackText {
    fn default() -> Self {
        Self::new()
    }
}

impl Write for StackText {
    fn write_str(&mut self, s: &str) -> fmt::Result {
        for ch in s.chars() {
            let mut utf8 = [0u8; 4];
            let bytes: &[u8] = match ch {
                '%' => b"%%",
                '\0' => b"?", // a NUL would cut the C string short
                _ => ch.encode_utf8(&mut utf8).as_bytes(),
            };
            if self.len + bytes.len() > self.buf.len() - 1 {
                return Ok(()); // truncated; the message so far is still logged
            }
            self.buf[self.len..self.len + bytes.len()].copy_from_slice(bytes);
            self.len += bytes.len();
        }
        Ok(())
    }
}

pub struct Logger {
    callback: fmi2CallbackLogger,
    environment: fmi2ComponentEnvironment,
    instance_name: CString,
    logging_on: bool,
    /// Enabled flags of the model's declared categories, in declaration order.
    enabled: Vec<bool>,
    declared: &'static [&'static str],
}

// The environment pointer belongs to the importer, which serialises calls per instance (FMI 2.0
// §2.1.5); the logger never dereferences it.
unsafe impl Send for Logger {}

impl Logger {
    pub fn new(
        callback: fmi2CallbackLogger,
        environment: fmi2ComponentEnvironment,
        instance_name: CString,
        logging_on: bool,
        declared: &'static [&'static str],
    ) -> Self {
        Self { callback, environment, instance_name, logging_on, enabled: vec![true; declared.len()], declared }
    }

    pub fn instance_name(&self) -> &str {
        self.instance_name.to_str().unwrap_or("?")
    }

    /// `fmi2SetDebugLogging`: with no categories, all are switched to `on`; otherwise the named
    /// ones are. Unknown names are returned as an error (and nothing changes).
    pub fn set_debug_logging(&mut self, on: bool, categories: &[&str]) -> Result<(), String> {
        if let Some(bad) = categories.iter().find(|c| !self.declared.contains(c)) {
            return Err(format!(
                "fmi2SetDebugLogging: unknown log category \"{bad}\"; declared: {}",
                self.declared.join(", ")
            ));
        }
        if categories.is_empty() {
            self.logging_on = on;
            self.enabled.iter_mut().for_each(|e| *e = on);
        } else {
            if on {
                self.logging_on = true;
            }
            for (k, name) in self.declared.iter().enumerate() {
                if categories.contains(name) {
                    self.enabled[k] = on;
                }
            }
        }
        Ok(())
    }

    fn is_enabled(&self, category: Category) -> bool {
        if matches!(category, Category::Error | Category::Fatal) {
            return true;
        }
        let on = |name: &str| self.declared.iter().position(|d| *d == name).is_some_and(|k| self.enabled[k]);
        self.logging_on && (on(category.declared_name()) || on("logAll"))
    }

    /// Logs `args` under `category` (no allocation).
    pub fn log(&self, category: Category, args: fmt::Arguments) {
        let Some(callback) = self.callback else { return };
        if !self.is_enabled(category) {
            return;
        }
        let mut text = StackText::new();
        let _ = text.write_fmt(args);
        let message = text.c_str();
        // SAFETY: all pointers are valid NUL-terminated strings for the duration of the call; the
        // message contains no conversion specification (every % is doubled), so no vararg is read.
        unsafe {
            callback(
                self.environment,
                self.instance_name.as_ptr(),
                category.status(),
                category.name().as_ptr() as *const c_char,
                message,
            )
        }
    }
}

/// `log!(logger, Category::Warning, "…", args)`.
#[macro_export]
macro_rules! log {
    ($logger:expr, $cat:expr, $($arg:tt)*) => {
        $logger.log($cat, format_args!($($arg)*))
    };
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn percent_signs_are_escaped_and_nul_replaced() {
        let mut t = StackText::new();
        write!(t, "100% of %s and %n\0").unwrap();
        assert_eq!(t.as_str(), "100%% of %%s and %%n?");
    }

    #[test]
    fn long_messages_are_truncated_on_a_character_boundary() {
        let mut t = StackText::new();
        for _ in 0..2000 {
            t.write_str("é").unwrap();
        }
        assert!(t.as_str().chars().all(|c| c == 'é'));
        assert!(t.as_str().len() <= 2047);
    }
}

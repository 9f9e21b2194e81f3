//! The Rust half of the importer's logger (FMI 2.0.2 section 2.1.5, `fmi2CallbackLogger`).
//!
//! The C shim `csrc/logger.c` receives the FMU's variadic call, formats it with `vsnprintf`
//! and calls `sink` with the finished text. Each instance owns one [`LogBook`]; its
//! address is the `componentEnvironment` given to `fmi2Instantiate`, so every message lands
//! in the book of the instance that sent it. The book keeps the most recent messages, which
//! an error report quotes, and prints warnings and errors to standard error when asked to.

use fmi_export::abi::Fmi2Status;
use std::collections::VecDeque;
use std::ffi::{c_char, c_int, c_void, CStr};
use std::sync::Mutex;

extern "C" {
    /// The variadic `fmi2CallbackLogger` defined in `csrc/logger.c`.
    pub fn gust_master_logger(
        env: *mut c_void,
        instance: *const c_char,
        status: c_int,
        category: *const c_char,
        message: *const c_char,
        ...
    );
}

/// How many messages a book keeps (the oldest are dropped first).
pub const KEPT_MESSAGES: usize = 64;

/// One message an FMU logged.
#[derive(Debug, Clone, PartialEq)]
pub struct LogMessage {
    /// The instance name the FMU reported.
    pub instance: String,
    /// The status the FMU gave the message.
    pub status: Fmi2Status,
    /// The log category (e.g. `logStatusError`).
    pub category: String,
    /// The message with the FMU's printf-style arguments substituted (by the C shim).
    pub text: String,
}

impl std::fmt::Display for LogMessage {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        write!(
            f,
            "[{}] {} ({}): {}",
            self.status.name(),
            self.instance,
            self.category,
            self.text
        )
    }
}

/// The log of one instance. `#[repr(C)]` with the sink first: the C shim reads that field.
#[repr(C)]
pub struct LogBook {
    sink: unsafe extern "C" fn(*mut c_void, *const c_char, c_int, *const c_char, *const c_char),
    /// Print warnings and worse to standard error as they arrive.
    print: bool,
    /// The instance name, for messages whose callback does not pass it (FMI 3.0).
    instance: String,
    messages: Mutex<VecDeque<LogMessage>>,
}

impl LogBook {
    /// An empty book; `print` echoes warnings and errors to standard error.
    pub fn new(print: bool) -> Box<LogBook> {
        Self::named(print, "")
    }

    /// An empty book of the instance `instance`.
    pub fn named(print: bool, instance: &str) -> Box<LogBook> {
        Box::new(LogBook {
            sink,
            print,
            instance: instance.to_string(),
            messages: Mutex::new(VecDeque::with_capacity(8)),
        })
    }

    /// The messages kept, oldest first.
    pub fn messages(&self) -> Vec<LogMessage> {
        self.messages
            .lock()
            .unwrap_or_else(|p| p.into_inner())
            .iter()
            .cloned()
            .collect()
    }

    /// The texts of the last `n` messages, oldest first.
    pub fn last_texts(&self, n: usize) -> Vec<String> {
        let g = self.messages.lock().unwrap_or_else(|p| p.into_inner());
        g.iter()
            .skip(g.len().saturating_sub(n))
            .map(|m| m.text.clone())
            .collect()
    }

    fn push(&self, message: LogMessage) {
        if self.print && message.status >= Fmi2Status::Warning {
            eprintln!("{message}");
        }
        let mut g = self.messages.lock().unwrap_or_else(|p| p.into_inner());
        if g.len() == KEPT_MESSAGES {
            g.pop_front();
        }
        g.push_back(message);
    }
}

/// A copy of the C string `p` (empty if null; invalid UTF-8 replaced).
///
/// # Safety
/// A non-null `p` must point to a NUL-terminated string valid for the duration of the call.
unsafe fn text(p: *const c_char) -> String {
    if p.is_null() {
        String::new()
    } else {
        // SAFETY: `p` is non-null and NUL-terminated, by this function's contract; the text
        // is copied before returning.
        unsafe { CStr::from_ptr(p) }.to_string_lossy().into_owned()
    }
}

/// Called by the C shim with the formatted message. Never unwinds into C.
///
/// # Safety
/// `env` is the address of a live [`LogBook`]; the strings are NUL-terminated or null.
unsafe extern "C" fn sink(
    env: *mut c_void,
    instance: *const c_char,
    status: c_int,
    category: *const c_char,
    message: *const c_char,
) {
    let _ = std::panic::catch_unwind(|| {
        if env.is_null() {
            return;
        }
        // SAFETY: the master passes the address of the instance's boxed LogBook, which lives
        // until after fmi2FreeInstance returns.
        let book = unsafe { &*(env as *const LogBook) };
        // SAFETY: each string is null or NUL-terminated and valid during this call: the FMU
        // passes its instance name and category (FMI 2.0.2 section 2.1.5), the shim its
        // formatted text, which it frees only after `sink` returns.
        let msg = unsafe {
            LogMessage {
                instance: text(instance),
                status: Fmi2Status::from_raw(status),
                category: text(category),
                text: text(message),
            }
        };
        book.push(msg);
    });
}

/// The FMI 3.0 `logMessage` callback (FMI 3.0 section 2.3.1): `env` is the instance's
/// [`LogBook`] (the `instanceEnvironment` given to `fmi3InstantiateCoSimulation`); the
/// message is plain text. Never unwinds into C.
///
/// # Safety
/// `env` is null or the address of a live [`LogBook`]; the strings are NUL-terminated or
/// null and valid during the call.
pub unsafe extern "C" fn log_message3(
    env: *mut c_void,
    status: c_int,
    category: *const c_char,
    message: *const c_char,
) {
    let _ = std::panic::catch_unwind(|| {
        if env.is_null() {
            return;
        }
        // SAFETY: the master passes the address of the instance's boxed LogBook, which lives
        // until after fmi3FreeInstance returns.
        let book = unsafe { &*(env as *const LogBook) };
        // SAFETY: each string is null or NUL-terminated and valid during this call (this
        // function's contract, FMI 3.0 section 2.3.1).
        let msg = unsafe {
            LogMessage {
                instance: book.instance.clone(),
                status: Fmi2Status::from_raw(status),
                category: text(category),
                text: text(message),
            }
        };
        book.push(msg);
    });
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_c_shim_formats_printf_arguments() {
        let book = LogBook::new(false);
        let env = &*book as *const LogBook as *mut c_void;
        // SAFETY: `env` is the address of `book`, alive for the call; the strings are
        // NUL-terminated literals and the variadic arguments match the format (%d a c_int,
        // %.2f an f64, %s a C string).
        unsafe {
            gust_master_logger(
                env,
                c"inst".as_ptr(),
                1,
                c"logStatusWarning".as_ptr(),
                c"x = %d, y = %.2f, s = %s".as_ptr(),
                42 as c_int,
                1.5f64,
                c"ok".as_ptr(),
            );
        }
        let long = "z".repeat(5000);
        let long_c = std::ffi::CString::new(long.clone()).unwrap();
        // SAFETY: as above; `long_c` outlives the call and matches the one %s.
        unsafe {
            gust_master_logger(
                env,
                c"inst".as_ptr(),
                3,
                c"logStatusError".as_ptr(),
                c"%s!".as_ptr(),
                long_c.as_ptr(),
            )
        };
        let m = book.messages();
        assert_eq!(m[0].text, "x = 42, y = 1.50, s = ok");
        assert_eq!(m[0].status, Fmi2Status::Warning);
        assert_eq!(m[0].instance, "inst");
        assert_eq!(
            m[1].text,
            format!("{long}!"),
            "messages longer than the stack buffer are kept whole"
        );
        assert_eq!(m[1].status, Fmi2Status::Error);
    }

    #[test]
    fn the_book_keeps_only_the_latest_messages() {
        let book = LogBook::new(false);
        let env = &*book as *const LogBook as *mut c_void;
        for k in 0..(KEPT_MESSAGES + 10) as c_int {
            // SAFETY: `env` is the address of `book`, alive for the call; the strings are
            // NUL-terminated literals and `k` is the c_int the one %d reads.
            unsafe {
                gust_master_logger(
                    env,
                    c"i".as_ptr(),
                    0,
                    c"logAll".as_ptr(),
                    c"m%d".as_ptr(),
                    k,
                )
            };
        }
        let m = book.messages();
        assert_eq!(m.len(), KEPT_MESSAGES);
        assert_eq!(m.last().unwrap().text, format!("m{}", KEPT_MESSAGES + 9));
        assert_eq!(
            book.last_texts(2),
            vec![
                format!("m{}", KEPT_MESSAGES + 8),
                format!("m{}", KEPT_MESSAGES + 9)
            ]
        );
    }
}

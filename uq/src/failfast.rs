//! Early stop of a batch whose first runs all fail the same way: a model that cannot run
//! in a region, or at all, costs a few runs instead of the whole design.
//!
//! Two failures are "the same" when their messages agree once every number in them is
//! blanked out (run-specific values such as the input vector or a timing differ; the kind
//! of failure does not).

use std::sync::Mutex;

/// Runs that must all fail alike, as the first to finish in a batch, before it stops.
pub const FIRST_RUNS: usize = 8;

/// The message with every number (digits with their sign, point and exponent) replaced
/// by `#`.
pub fn failure_signature(message: &str) -> String {
    let mut out = String::with_capacity(message.len());
    let mut chars = message.chars().peekable();
    while let Some(c) = chars.next() {
        if c.is_ascii_digit() {
            while let Some(&n) = chars.peek() {
                if n.is_ascii_digit() || n == '.' || n == 'e' || n == 'E' || n == '-' || n == '+' {
                    chars.next();
                } else {
                    break;
                }
            }
            if out.ends_with('-') {
                out.pop();
            }
            out.push('#');
        } else {
            out.push(c);
        }
    }
    out
}

/// Watches the first [`FIRST_RUNS`] outcomes of a batch.
#[derive(Default)]
pub struct FailFast {
    state: Mutex<State>,
}

#[derive(Default)]
struct State {
    seen: usize,
    alike: bool,
    first: Option<(String, String)>,
    tripped: bool,
}

impl FailFast {
    /// Records one finished run (`Err(message)` when it failed); returns true once the
    /// first [`FIRST_RUNS`] runs have all failed with the same signature.
    pub fn observe(&self, outcome: Result<(), &str>) -> bool {
        let mut s = self.state.lock().expect("fail-fast state poisoned");
        if s.tripped {
            return true;
        }
        if s.seen >= FIRST_RUNS {
            return false;
        }
        s.seen += 1;
        match outcome {
            Ok(()) => s.alike = false,
            Err(m) => {
                let sig = failure_signature(m);
                match &s.first {
                    None if s.seen == 1 => {
                        s.first = Some((sig, m.to_string()));
                        s.alike = true;
                    }
                    Some((f, _)) if *f == sig => {}
                    _ => s.alike = false,
                }
            }
        }
        if s.seen == FIRST_RUNS && s.alike {
            s.tripped = true;
        }
        s.tripped
    }

    /// The common failure, once tripped.
    pub fn reason(&self) -> Option<String> {
        let s = self.state.lock().expect("fail-fast state poisoned");
        s.tripped
            .then(|| s.first.as_ref().map(|f| f.1.clone()))
            .flatten()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn same_kind_of_failure_trips_after_the_first_runs() {
        assert_eq!(
            failure_signature("exit status 127 at x = [1.5, -2e-3]; took 0.25 s"),
            "exit status # at x = [#, #]; took # s"
        );
        let f = FailFast::default();
        for k in 0..FIRST_RUNS - 1 {
            assert!(!f.observe(Err(&format!("not found at x = [{k}.5]"))));
        }
        assert!(f.observe(Err("not found at x = [9.25]")));
        assert!(f.reason().unwrap().starts_with("not found"));
        let g = FailFast::default();
        g.observe(Ok(()));
        for _ in 0..2 * FIRST_RUNS {
            assert!(!g.observe(Err("boom")));
        }
        let h = FailFast::default();
        for k in 0..FIRST_RUNS {
            let m = if k == 3 { "other" } else { "boom" };
            assert!(!h.observe(Err(m)));
        }
    }
}

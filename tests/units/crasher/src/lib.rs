//! Test fixture (not product): a unit that misbehaves on purpose, for the process-isolation
//! tests of the UQ layer (`uq/tests/integration/isolation.rs`). It has one parameter `x` and
//! one output `y`. On the first `fmi2DoStep`:
//!
//! | `x` in              | behaviour                                                    |
//! |---------------------|--------------------------------------------------------------|
//! | [`SEGFAULT`]        | writes through a null pointer: a real `SIGSEGV`              |
//! | [`HANG`]            | loops forever (sleeping, so an idle hang does not burn a core)|
//! | [`ABORT`]           | `std::process::abort()`: `SIGABRT`                           |
//! | anywhere else       | `y = smooth(x)` ([`smooth`]), held constant over the run     |
//!
//! No master can survive the first and third in-process; the second never returns. They
//! stand for third-party FMUs that do such things.

use fmi_export::{
    Context, Description, Kind, RealRef, TableBuilder, Unit, UnitError, UnitInfo, Values,
};
use std::ops::Range;

/// Values of `x` for which the unit segfaults.
pub const SEGFAULT: Range<f64> = 0.20..0.25;
/// Values of `x` for which the unit loops forever.
pub const HANG: Range<f64> = 0.50..0.55;
/// Values of `x` for which the unit aborts.
pub const ABORT: Range<f64> = 0.80..0.85;

/// The well-behaved response `y = sin(2 pi x) + x^2` (dimensionless; a made-up smooth
/// function so tests can check intact runs exactly).
pub fn smooth(x: f64) -> f64 {
    (2.0 * std::f64::consts::PI * x).sin() + x * x
}

/// Handles into the value store.
pub struct CrasherVars {
    /// Parameter x \[1\]: the values listed in the module documentation make the unit misbehave.
    pub x: RealRef,
    /// Output y = sin(2π x) + x² \[1\] where x does not misbehave ([`smooth`]).
    pub y: RealRef,
}

/// The misbehaving unit: its parameter `x`, read at initialisation, decides on the first step
/// whether it crashes, hangs, aborts or answers [`smooth`].
pub struct Crasher {
    x: f64,
}

impl Unit for Crasher {
    type Vars = CrasherVars;

    fn describe() -> Description<CrasherVars> {
        let mut t = TableBuilder::new();
        let vars = CrasherVars {
            x: t.real(
                "x",
                Kind::PARAMETER,
                Some(0.0),
                "1",
                "Input x (crashes in some ranges)",
            ),
            y: t.real("y", Kind::OUTPUT, None, "1", "Output y = sin(2 pi x) + x^2"),
        };
        let info = UnitInfo {
            model_name: "Crasher".into(),
            model_identifier: "crasher".into(),
            description: "Segfaults, hangs or aborts for chosen ranges of x (test fixture)".into(),
            version: env!("CARGO_PKG_VERSION").into(),
            author: "gust-uq".into(),
            default_experiment: Some((0.0, 0.1, 0.05)),
            fixed_step: false,
            can_save_state: false,
        };
        Description::new(info, t.finish(), vars)
    }

    fn initialize(v: &CrasherVars, values: &mut Values, _ctx: &Context) -> Result<Self, UnitError> {
        let x = values.get(v.x);
        if !x.is_finite() {
            return Err(UnitError::Parameter {
                name: "x".into(),
                value: x.to_string(),
                reason: "must be finite".into(),
            });
        }
        values.set(v.y, smooth(x));
        Ok(Crasher { x })
    }

    fn do_step(
        &mut self,
        v: &CrasherVars,
        values: &mut Values,
        _t: f64,
        _h: f64,
        _ctx: &Context,
    ) -> Result<(), UnitError> {
        let x = self.x;
        if SEGFAULT.contains(&x) {
            let p: *mut u64 = std::hint::black_box(std::ptr::null_mut());
            // SAFETY: none: this is the deliberate crash the fixture exists for.
            unsafe { std::ptr::write_volatile(p, 0xdead) };
        }
        if HANG.contains(&x) {
            loop {
                std::thread::sleep(std::time::Duration::from_millis(20));
            }
        }
        if ABORT.contains(&x) {
            std::process::abort();
        }
        values.set(v.y, smooth(x));
        Ok(())
    }
}

fmi_export::export_fmu!(Crasher);

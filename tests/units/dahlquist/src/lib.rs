//! Test fixture (not product): the Dahlquist test equation x' = −k x as an FMI 2.0
//! Co-Simulation unit, advanced with the exact solution x(t + h) = x(t) e^(−k h), so an
//! importer's trajectory can be compared with x(t) = x0 e^(−k t) to round-off.
//!
//! `fail.panic_in_step` makes `fmi2DoStep` panic, which the export layer must turn into a
//! logged `fmi2Error` without taking the host process down. `terminate_at` makes the unit
//! end the simulation (FMI 2.0.2 section 4.2.3): the first step that would pass that time is
//! not taken, `fmi2DoStep` returns `fmi2Discard` and `fmi2GetBooleanStatus(fmi2Terminated)`
//! answers true; `fail.discard_at` discards that step the same way but without asking to
//! terminate. The state x saves and restores through the FMU-state functions.

use fmi_export::{
    BooleanRef, Context, Description, Kind, RealRef, TableBuilder, Unit, UnitError, UnitInfo,
    Values,
};

/// Handles into the value store.
pub struct DahlquistVars {
    k: RealRef,
    x0: RealRef,
    x: RealRef,
    der_x: RealRef,
    panic_in_step: BooleanRef,
    terminate_at: RealRef,
    discard_at: RealRef,
}

/// The model: the current state.
pub struct Dahlquist {
    x: f64,
    k: f64,
}

impl Unit for Dahlquist {
    type Vars = DahlquistVars;

    fn describe() -> Description<DahlquistVars> {
        let mut t = TableBuilder::new();
        let vars = DahlquistVars {
            k: t.real("k", Kind::PARAMETER, Some(1.0), "1/s", "Decay rate k"),
            x0: t.real("x0", Kind::PARAMETER, Some(1.0), "1", "Initial state x(t0)"),
            x: t.real(
                "x",
                Kind::OUTPUT,
                None,
                "1",
                "State x(t) = x0 exp(-k (t - t0))",
            ),
            der_x: t.real("der_x", Kind::OUTPUT, None, "1/s", "Rate x'(t) = -k x(t)"),
            panic_in_step: t.boolean(
                "fail.panic_in_step",
                Kind::PARAMETER,
                Some(false),
                "Test switch: panic inside fmi2DoStep",
            ),
            terminate_at: t.real(
                "terminate_at",
                Kind::PARAMETER,
                Some(-1.0),
                "s",
                "End the simulation before the first step that would pass this time (negative: never)",
            ),
            discard_at: t.real(
                "fail.discard_at",
                Kind::PARAMETER,
                Some(-1.0),
                "s",
                "Test switch: discard (without terminating) the first step that would pass this time (negative: never)",
            ),
        };
        let info = UnitInfo {
            model_name: "Dahlquist".into(),
            model_identifier: "dahlquist".into(),
            description:
                "Dahlquist test equation x' = -k x, solved exactly per step (test fixture)".into(),
            version: env!("CARGO_PKG_VERSION").into(),
            author: "gust-uq".into(),
            default_experiment: Some((0.0, 10.0, 0.1)),
            fixed_step: false,
            can_save_state: true,
        };
        Description::new(info, t.finish(), vars)
    }

    fn initialize(
        v: &DahlquistVars,
        values: &mut Values,
        _ctx: &Context,
    ) -> Result<Self, UnitError> {
        let k = values.get(v.k);
        if !k.is_finite() {
            return Err(UnitError::Parameter {
                name: "k".into(),
                value: k.to_string(),
                reason: "must be finite".into(),
            });
        }
        let x = values.get(v.x0);
        values.set(v.x, x);
        values.set(v.der_x, -k * x);
        Ok(Dahlquist { x, k })
    }

    fn do_step(
        &mut self,
        v: &DahlquistVars,
        values: &mut Values,
        t: f64,
        h: f64,
        _ctx: &Context,
    ) -> Result<(), UnitError> {
        if values.get_bool(v.panic_in_step) {
            panic!("deliberate panic in Dahlquist::do_step (fail.panic_in_step = true)");
        }
        let terminate_at = values.get(v.terminate_at);
        if passes(t + h, terminate_at) {
            return Err(UnitError::Terminate {
                time: t,
                reason: format!("terminate_at = {terminate_at} s"),
            });
        }
        let discard_at = values.get(v.discard_at);
        if passes(t + h, discard_at) {
            return Err(UnitError::Discard {
                time: t,
                reason: format!("fail.discard_at = {discard_at} s"),
            });
        }
        self.x *= (-self.k * h).exp();
        values.set(v.x, self.x);
        values.set(v.der_x, -self.k * self.x);
        Ok(())
    }

    fn save_state(&self) -> Result<Vec<u8>, UnitError> {
        fmi_export::state::encode(&self.x)
    }

    fn restore_state(&mut self, _v: &DahlquistVars, state: &[u8]) -> Result<(), UnitError> {
        self.x = fmi_export::state::decode(state)?;
        Ok(())
    }
}

/// Whether a step ending at `end` [s] passes the time `at` [s] (a negative `at`: never); a
/// step ending on `at` up to round-off (the master computes t_n = t0 + n h) does not.
fn passes(end: f64, at: f64) -> bool {
    at >= 0.0 && end > at + 1e-9 * at.max(1.0)
}

fmi_export::export_fmu!(Dahlquist);

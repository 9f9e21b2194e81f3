//! Test fixture (not product): a signal source for the co-simulation ordering tests.
//!
//! Outputs, at every communication point `t`: `y = a t²` \[m\] and `count`, the number of
//! steps taken since initialisation; `a` [m/s²] is a parameter. The values are exact in
//! binary floating point for dyadic `t` and `a`, so a test can state the sequence a
//! Gauss-Seidel master must produce by hand.

use fmi_export::{
    Context, Description, IntegerRef, Kind, RealRef, TableBuilder, Unit, UnitError, UnitInfo,
    Values,
};

/// Handles into the value store.
pub struct SourceVars {
    a: RealRef,
    y: RealRef,
    count: IntegerRef,
}

/// The source's state: the step count and the coefficient.
pub struct Source {
    a: f64,
    count: i32,
}

impl Unit for Source {
    type Vars = SourceVars;

    fn describe() -> Description<SourceVars> {
        let mut t = TableBuilder::new();
        let vars = SourceVars {
            a: t.real(
                "a",
                Kind::PARAMETER,
                Some(1.0),
                "m/s2",
                "Coefficient a of y = a t^2",
            ),
            y: t.real(
                "y",
                Kind::OUTPUT,
                None,
                "m",
                "y = a t^2 at the communication point",
            ),
            count: t.integer(
                "count",
                Kind::DISCRETE_OUTPUT,
                None,
                "Steps taken since initialisation",
            ),
        };
        let info = UnitInfo {
            model_name: "Source".into(),
            model_identifier: "source".into(),
            description: "Signal source y = a t^2 with a step counter (test fixture)".into(),
            version: env!("CARGO_PKG_VERSION").into(),
            author: "gust-uq".into(),
            default_experiment: Some((0.0, 2.0, 0.25)),
            fixed_step: false,
            can_save_state: false,
        };
        Description::new(info, t.finish(), vars)
    }

    fn initialize(v: &SourceVars, values: &mut Values, ctx: &Context) -> Result<Self, UnitError> {
        let a = values.get(v.a);
        if !a.is_finite() {
            return Err(UnitError::Parameter {
                name: "a".into(),
                value: a.to_string(),
                reason: "must be finite".into(),
            });
        }
        let t = ctx.start_time;
        values.set(v.y, a * t * t);
        values.set_int(v.count, 0);
        Ok(Source { a, count: 0 })
    }

    fn do_step(
        &mut self,
        v: &SourceVars,
        values: &mut Values,
        t: f64,
        h: f64,
        _ctx: &Context,
    ) -> Result<(), UnitError> {
        let t1 = t + h;
        self.count += 1;
        values.set(v.y, self.a * t1 * t1);
        values.set_int(v.count, self.count);
        Ok(())
    }
}

fmi_export::export_fmu!(Source);

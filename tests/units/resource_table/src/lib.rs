//! Test fixture (not product): a unit that reads a file from its `resources/` folder
//! (`resources/table.txt`, shipped in the FMU by the packager), to check that an importer
//! passes a working `fmuResourceLocation`.
//!
//! The table holds rows `t w` (seconds, metres per second) after `#` comment lines; the
//! first comment line `# title: ...` names it. Outputs: `w = scale · w_table(t)` [m/s], the
//! table linearly interpolated in time and held constant outside its range; `rows`, the
//! number of rows read; `title`, the title.

use fmi_export::{
    Context, Description, IntegerRef, Kind, RealRef, StringRef, TableBuilder, Unit, UnitError,
    UnitInfo, Values,
};

/// Handles into the value store.
pub struct ResourceTableVars {
    scale: RealRef,
    w: RealRef,
    rows: IntegerRef,
    title: StringRef,
}

/// The table read at initialisation.
pub struct ResourceTable {
    t: Vec<f64>,
    w: Vec<f64>,
    scale: f64,
}

impl ResourceTable {
    /// Piecewise-linear interpolation of the table at `t`, constant outside it.
    fn at(&self, t: f64) -> f64 {
        let n = self.t.len();
        if t <= self.t[0] {
            return self.w[0];
        }
        if t >= self.t[n - 1] {
            return self.w[n - 1];
        }
        let k = self.t.partition_point(|&x| x <= t) - 1;
        let s = (t - self.t[k]) / (self.t[k + 1] - self.t[k]);
        self.w[k] + s * (self.w[k + 1] - self.w[k])
    }
}

/// Parses the table text: returns (title, times, values).
pub fn parse_table(text: &str) -> Result<(String, Vec<f64>, Vec<f64>), String> {
    let mut title = String::new();
    let (mut ts, mut ws) = (Vec::new(), Vec::new());
    for (k, line) in text.lines().enumerate() {
        let line = line.trim();
        if let Some(c) = line.strip_prefix('#') {
            if let Some(t) = c.trim().strip_prefix("title:") {
                title = t.trim().to_string();
            }
            continue;
        }
        if line.is_empty() {
            continue;
        }
        let mut it = line.split_whitespace().map(str::parse::<f64>);
        match (it.next(), it.next(), it.next()) {
            (Some(Ok(t)), Some(Ok(w)), None) if t.is_finite() && w.is_finite() => {
                if ts.last().is_some_and(|&p| t <= p) {
                    return Err(format!("line {}: times must increase", k + 1));
                }
                ts.push(t);
                ws.push(w);
            }
            _ => {
                return Err(format!(
                    "line {}: expected two finite numbers, got {line:?}",
                    k + 1
                ))
            }
        }
    }
    if ts.is_empty() {
        return Err("the table has no rows".into());
    }
    Ok((title, ts, ws))
}

impl Unit for ResourceTable {
    type Vars = ResourceTableVars;

    fn describe() -> Description<ResourceTableVars> {
        let mut t = TableBuilder::new();
        let vars = ResourceTableVars {
            scale: t.real(
                "scale",
                Kind::PARAMETER,
                Some(1.0),
                "1",
                "Factor on the tabulated values",
            ),
            w: t.real(
                "w",
                Kind::OUTPUT,
                None,
                "m/s",
                "scale * table(t), linearly interpolated",
            ),
            rows: t.integer(
                "rows",
                Kind::DISCRETE_OUTPUT,
                None,
                "Rows read from resources/table.txt",
            ),
            title: t.string(
                "title",
                Kind::DISCRETE_OUTPUT,
                None,
                "Title line of the table",
            ),
        };
        let info = UnitInfo {
            model_name: "ResourceTable".into(),
            model_identifier: "resource_table".into(),
            description: "Interpolates a table read from its resources folder (test fixture)"
                .into(),
            version: env!("CARGO_PKG_VERSION").into(),
            author: "gust-uq".into(),
            default_experiment: Some((0.0, 2.0, 0.05)),
            fixed_step: false,
            can_save_state: false,
        };
        Description::new(info, t.finish(), vars)
    }

    fn initialize(
        v: &ResourceTableVars,
        values: &mut Values,
        ctx: &Context,
    ) -> Result<Self, UnitError> {
        let dir = ctx.resources.as_ref().ok_or_else(|| {
            UnitError::Other(
                "no fmuResourceLocation was given, so resources/table.txt cannot be read".into(),
            )
        })?;
        let path = dir.join("table.txt");
        let text = std::fs::read_to_string(&path)
            .map_err(|e| UnitError::Other(format!("{}: {e}", path.display())))?;
        let (title, t, w) =
            parse_table(&text).map_err(|e| UnitError::Other(format!("{}: {e}", path.display())))?;
        let scale = values.get(v.scale);
        if !scale.is_finite() {
            return Err(UnitError::Parameter {
                name: "scale".into(),
                value: scale.to_string(),
                reason: "must be finite".into(),
            });
        }
        values.set_int(v.rows, t.len() as i32);
        values.set_str(v.title, &title);
        let unit = ResourceTable { t, w, scale };
        values.set(v.w, unit.scale * unit.at(ctx.start_time));
        Ok(unit)
    }

    fn do_step(
        &mut self,
        v: &ResourceTableVars,
        values: &mut Values,
        t: f64,
        h: f64,
        _ctx: &Context,
    ) -> Result<(), UnitError> {
        values.set(v.w, self.scale * self.at(t + h));
        Ok(())
    }
}

fmi_export::export_fmu!(ResourceTable);

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_shipped_table_parses_and_interpolates() {
        let text = include_str!("../resources/table.txt");
        let (title, t, w) = parse_table(text).unwrap();
        assert_eq!(title, "vertical gust speed profile (test fixture)");
        let u = ResourceTable { t, w, scale: 1.0 };
        assert_eq!(u.at(-1.0), 0.0);
        assert_eq!(u.at(0.375), 1.25);
        assert_eq!(u.at(9.0), 0.25);
        assert!(parse_table("0 1\n0 2\n").is_err());
    }
}

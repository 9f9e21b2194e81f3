//! Recorded trajectories: one time column and one column per recorded variable, kept in
//! memory and written as CSV.
//!
//! CSV format: a header `time,<component.variable>,...`, then one row per communication
//! point. Reals are written with Rust's shortest round-trip formatting (reading them back
//! gives the identical `f64`), Integers as integers, Booleans as `1`/`0`, Strings quoted
//! as RFC 4180 requires when they contain a comma, a quote or a line break.

use std::io::Write;

/// The values of one recorded variable over time.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
pub enum Series {
    /// Samples of a Real variable.
    Real(Vec<f64>),
    /// Samples of an Integer (or Enumeration) variable.
    Integer(Vec<i32>),
    /// Samples of a Boolean variable.
    Boolean(Vec<bool>),
    /// Samples of a String variable.
    String(Vec<String>),
}

impl Series {
    /// Number of samples.
    pub fn len(&self) -> usize {
        match self {
            Series::Real(v) => v.len(),
            Series::Integer(v) => v.len(),
            Series::Boolean(v) => v.len(),
            Series::String(v) => v.len(),
        }
    }

    /// Whether there is no sample.
    pub fn is_empty(&self) -> bool {
        self.len() == 0
    }

    /// Sample `k` as CSV text.
    fn csv_cell(&self, k: usize, out: &mut String) {
        use std::fmt::Write as _;
        match self {
            Series::Real(v) => real_text(v[k], out),
            Series::Integer(v) => {
                let _ = write!(out, "{}", v[k]);
            }
            Series::Boolean(v) => out.push(if v[k] { '1' } else { '0' }),
            Series::String(v) => quote(&v[k], out),
        }
    }

    /// Sample `k` as display text.
    pub fn text(&self, k: usize) -> String {
        match self {
            Series::Real(v) => {
                let mut s = String::new();
                real_text(v[k], &mut s);
                s
            }
            Series::Integer(v) => format!("{}", v[k]),
            Series::Boolean(v) => format!("{}", v[k]),
            Series::String(v) => format!("{:?}", v[k]),
        }
    }
}

/// Shortest round-trip text of `x`: plain digits for moderate magnitudes, else `1.5e-17`.
pub fn real_text(x: f64, out: &mut String) {
    use std::fmt::Write as _;
    let a = x.abs();
    if a == 0.0 || (1e-5..1e16).contains(&a) || !a.is_finite() {
        let _ = write!(out, "{x}");
    } else {
        let _ = write!(out, "{x:e}");
    }
}

fn quote(s: &str, out: &mut String) {
    if s.contains([',', '"', '\n', '\r']) {
        out.push('"');
        out.push_str(&s.replace('"', "\"\""));
        out.push('"');
    } else {
        out.push_str(s);
    }
}

/// The history of one recorded variable: its name, its unit and one sample per communication
/// point.
#[derive(Debug, Clone, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Column {
    /// `component.variable`.
    pub name: String,
    /// Declared unit of a Real variable.
    pub unit: Option<String>,
    /// The samples, one per communication point.
    pub values: Series,
}

/// Recorded trajectories of one run.
#[derive(Debug, Clone, PartialEq, Default, serde::Serialize, serde::Deserialize)]
pub struct Trajectories {
    /// Communication points \[s\].
    pub time: Vec<f64>,
    /// One column per recorded variable, each with one sample per entry of `time`.
    pub columns: Vec<Column>,
}

impl Trajectories {
    /// The column called `name` (`component.variable`).
    pub fn column(&self, name: &str) -> Option<&Column> {
        self.columns.iter().find(|c| c.name == name)
    }

    /// The samples of a Real column.
    pub fn real(&self, name: &str) -> Option<&[f64]> {
        match &self.column(name)?.values {
            Series::Real(v) => Some(v),
            _ => None,
        }
    }

    /// The samples of an Integer column.
    pub fn integer(&self, name: &str) -> Option<&[i32]> {
        match &self.column(name)?.values {
            Series::Integer(v) => Some(v),
            _ => None,
        }
    }

    /// The samples of a Boolean column.
    pub fn boolean(&self, name: &str) -> Option<&[bool]> {
        match &self.column(name)?.values {
            Series::Boolean(v) => Some(v),
            _ => None,
        }
    }

    /// The samples of a String column.
    pub fn string(&self, name: &str) -> Option<&[String]> {
        match &self.column(name)?.values {
            Series::String(v) => Some(v),
            _ => None,
        }
    }

    /// Writes the CSV described in the module documentation.
    pub fn write_csv<W: Write>(&self, mut w: W) -> std::io::Result<()> {
        let mut line = String::from("time");
        for c in &self.columns {
            line.push(',');
            quote(&c.name, &mut line);
        }
        line.push('\n');
        w.write_all(line.as_bytes())?;
        for k in 0..self.time.len() {
            line.clear();
            real_text(self.time[k], &mut line);
            for c in &self.columns {
                line.push(',');
                c.values.csv_cell(k, &mut line);
            }
            line.push('\n');
            w.write_all(line.as_bytes())?;
        }
        w.flush()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn csv_round_trips_reals_and_quotes_strings() {
        let t = Trajectories {
            time: vec![0.0, 0.1],
            columns: vec![
                Column {
                    name: "a.x".into(),
                    unit: None,
                    values: Series::Real(vec![1.0 / 3.0, -2.5e-17]),
                },
                Column {
                    name: "a.b".into(),
                    unit: None,
                    values: Series::Boolean(vec![true, false]),
                },
                Column {
                    name: "a.s".into(),
                    unit: None,
                    values: Series::String(vec!["x,y".into(), "say \"hi\"".into()]),
                },
            ],
        };
        let mut out = Vec::new();
        t.write_csv(&mut out).unwrap();
        let text = String::from_utf8(out).unwrap();
        let lines: Vec<&str> = text.lines().collect();
        assert_eq!(lines[0], "time,a.x,a.b,a.s");
        assert_eq!(lines[1], "0,0.3333333333333333,1,\"x,y\"");
        assert_eq!(lines[2], "0.1,-2.5e-17,0,\"say \"\"hi\"\"\"");
        let back: f64 = lines[1].split(',').nth(1).unwrap().parse().unwrap();
        assert_eq!(back, 1.0 / 3.0);
    }
}

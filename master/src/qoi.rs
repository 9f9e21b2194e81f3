//! Quantities of interest: reductions of a recorded history over the communication points
//! (DESIGN.md section 4: the maximum of the tip displacement, the mean of the strain energy).
//!
//! A system file can name its QoIs in an annotation of type `org.gust-uq.master`
//! (`<Qoi name="max_tip_displacement" reduction="max" variable="struct.tip_dz"/>`), and
//! `master run --qoi max:struct.tip_dz` adds more; `master run` prints them after the run.

use crate::record::Trajectories;

/// How a QoI reduces a history.
#[derive(Clone, Copy, Debug, PartialEq, Eq, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Reduction {
    /// max_k x(t_k).
    Max,
    /// min_k x(t_k).
    Min,
    /// (1/N) Σ_k x(t_k) over the N communication points, t_0 included.
    Mean,
    /// Σ_k x(t_k) / (N − 1): every communication point t_0 … t_(N−1) summed, divided by the
    /// number of steps N − 1 (the companion script's average strain energy, which counts its
    /// zero start and divides by the step count). Equals `mean` × N/(N − 1).
    StepAverage,
    /// x at the last communication point.
    Last,
}

impl Reduction {
    /// Every reduction's name, as [`Reduction::parse`] reads them.
    pub const NAMES: &'static str = "max, min, mean, step_average or last";

    /// Parses `max`, `min`, `mean`, `step_average` or `last`.
    pub fn parse(s: &str) -> Option<Self> {
        Some(match s {
            "max" => Reduction::Max,
            "min" => Reduction::Min,
            "mean" => Reduction::Mean,
            "step_average" => Reduction::StepAverage,
            "last" => Reduction::Last,
            _ => return None,
        })
    }

    /// The name `parse` reads.
    pub fn name(self) -> &'static str {
        match self {
            Reduction::Max => "max",
            Reduction::Min => "min",
            Reduction::Mean => "mean",
            Reduction::StepAverage => "step_average",
            Reduction::Last => "last",
        }
    }

    /// The reduced value and, for max/min/last, the index it was taken at (the first on
    /// ties). `None` for an empty history.
    pub fn apply(self, h: &[f64]) -> Option<(f64, Option<usize>)> {
        if h.is_empty() {
            return None;
        }
        let pick = |better: fn(f64, f64) -> bool| {
            let mut k = 0;
            for (i, &v) in h.iter().enumerate() {
                if better(v, h[k]) {
                    k = i;
                }
            }
            (h[k], Some(k))
        };
        Some(match self {
            Reduction::Max => pick(|a, b| a > b),
            Reduction::Min => pick(|a, b| a < b),
            Reduction::Mean => (h.iter().sum::<f64>() / h.len() as f64, None),
            Reduction::StepAverage => (h.iter().sum::<f64>() / (h.len() - 1).max(1) as f64, None),
            Reduction::Last => (h[h.len() - 1], Some(h.len() - 1)),
        })
    }

    /// The derivative of the reduced value from the history `d` of the variable's tangent,
    /// `at` being the index [`Reduction::apply`] returned: the tangent at that point for
    /// max, min and last (the arg-max does not move under a small perturbation), the same
    /// average of the tangents for mean and step_average. `None` for an empty history.
    pub fn tangent(self, d: &[f64], at: Option<usize>) -> Option<f64> {
        match (self, at) {
            (Reduction::Mean | Reduction::StepAverage, _) => self.apply(d).map(|(v, _)| v),
            (_, Some(k)) => d.get(k).copied(),
            (_, None) => None,
        }
    }
}

/// A named QoI of a system.
#[derive(Clone, Debug, PartialEq)]
pub struct QoiDef {
    /// Name shown in the summary.
    pub name: String,
    pub reduction: Reduction,
    /// The recorded Real variable, `component.variable`.
    pub variable: String,
}

impl QoiDef {
    /// Parses the CLI form `REDUCTION:component.variable[=NAME]`.
    pub fn parse_cli(text: &str) -> Result<Self, String> {
        let (spec, name) = match text.split_once('=') {
            Some((s, n)) => (s, Some(n)),
            None => (text, None),
        };
        let (r, var) = spec.split_once(':').ok_or_else(|| format!("--qoi {text:?}: expected REDUCTION:component.variable (e.g. max:struct.tip_dz)"))?;
        let reduction = Reduction::parse(r).ok_or_else(|| format!("--qoi {text:?}: reduction {r:?} is not {}", Reduction::NAMES))?;
        Ok(QoiDef { name: name.map(str::to_string).unwrap_or_else(|| format!("{r}({var})")), reduction, variable: var.to_string() })
    }

    /// Its value on `t`, with the time it was taken at (max/min/last).
    pub fn evaluate(&self, t: &Trajectories) -> Result<(f64, Option<f64>), String> {
        let h = t.real(&self.variable).ok_or_else(|| format!("QoI {}: `{}` is not a recorded Real variable", self.name, self.variable))?;
        let (v, k) = self.reduction.apply(h).ok_or_else(|| format!("QoI {}: `{}` has no samples", self.name, self.variable))?;
        Ok((v, k.map(|k| t.time[k])))
    }
}

/// A figure of recorded histories against time: one panel per variable.
#[derive(Clone, Debug, PartialEq)]
pub struct FigureDef {
    /// File stem (`.png` and `.svg` are written).
    pub name: String,
    /// Title.
    pub title: String,
    /// The variables, top to bottom.
    pub variables: Vec<String>,
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn reductions_pick_the_right_point() {
        let h = [1.0, 3.0, 2.0, 3.0, 0.5];
        assert_eq!(Reduction::Max.apply(&h), Some((3.0, Some(1))));
        assert_eq!(Reduction::Min.apply(&h), Some((0.5, Some(4))));
        assert_eq!(Reduction::Mean.apply(&h), Some((1.9, None)));
        assert_eq!(Reduction::Last.apply(&h), Some((0.5, Some(4))));
        assert_eq!(Reduction::StepAverage.apply(&h), Some((9.5 / 4.0, None)));
        assert_eq!(Reduction::Max.apply(&[]), None);
        let d = [0.1, 0.2, 0.3, 0.4, 0.5];
        assert_eq!(Reduction::Max.tangent(&d, Some(1)), Some(0.2));
        assert_eq!(Reduction::StepAverage.tangent(&d, None), Some(1.5 / 4.0));
        assert_eq!(Reduction::Mean.tangent(&d, None), Some(0.3));
    }

    #[test]
    fn cli_form() {
        let q = QoiDef::parse_cli("max:struct.tip_dz=max_tip").unwrap();
        assert_eq!((q.name.as_str(), q.reduction, q.variable.as_str()), ("max_tip", Reduction::Max, "struct.tip_dz"));
        assert_eq!(QoiDef::parse_cli("mean:a.b").unwrap().name, "mean(a.b)");
        assert!(QoiDef::parse_cli("median:a.b").is_err());
        assert!(QoiDef::parse_cli("a.b").is_err());
    }
}

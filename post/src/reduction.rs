//! Reductions of a history x(t_k) over the communication points t_0 … t_(N−1) to one number
//! (docs/design.md section 4: the maximum of the tip displacement, the average of the strain
//! energy), and the matching derivative from the history of the variable's tangent.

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
    /// The Kreisselmeier-Steinhauser aggregate (1/ρ) ln Σ_k exp(ρ x(t_k)) at the companion
    /// script's ρ = [`KS_RHO`] \[1/m\] (Kreisselmeier & Steinhauser 1979, eq. 4): an upper bound
    /// of the maximum, within ln(N)/ρ of it. Applied to a history of per-time KS values at the
    /// same ρ (a structural unit's `ks_displacement` with `ks_rho` = 300) it is the KS over
    /// every degree of freedom and time level, the script's maximum displacement.
    Ks,
}

/// The weight ρ \[1/m\] of [`Reduction::Ks`], the companion script's.
pub const KS_RHO: f64 = 300.0;

impl Reduction {
    /// Every reduction's name, as [`Reduction::parse`] reads them.
    pub const NAMES: &'static str = "max, min, mean, step_average, last or ks";

    /// Parses `max`, `min`, `mean`, `step_average`, `last` or `ks`.
    pub fn parse(s: &str) -> Option<Self> {
        Some(match s {
            "max" => Reduction::Max,
            "min" => Reduction::Min,
            "mean" => Reduction::Mean,
            "step_average" => Reduction::StepAverage,
            "last" => Reduction::Last,
            "ks" => Reduction::Ks,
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
            Reduction::Ks => "ks",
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
            Reduction::Ks => {
                let (max, _) = pick(|a, b| a > b);
                let sum: f64 = h.iter().map(|v| (KS_RHO * (v - max)).exp()).sum();
                (max + sum.ln() / KS_RHO, None)
            }
        })
    }

    /// The derivative of the reduced value from the history `d` of the variable's tangent,
    /// `at` being the index [`Reduction::apply`] returned: the tangent at that point for
    /// max, min and last (the arg-max does not move under a small perturbation), the same
    /// average of the tangents for mean and step_average. `None` for an empty history, and
    /// for `ks`, whose derivative weighs the tangents by the values' softmax (a history this
    /// method does not see).
    pub fn tangent(self, d: &[f64], at: Option<usize>) -> Option<f64> {
        match (self, at) {
            (Reduction::Ks, _) => None,
            (Reduction::Mean | Reduction::StepAverage, _) => self.apply(d).map(|(v, _)| v),
            (_, Some(k)) => d.get(k).copied(),
            (_, None) => None,
        }
    }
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
        // KS: above the maximum, within ln(N)/ρ of it, and the maximum for one point.
        let (ks, at) = Reduction::Ks.apply(&h).unwrap();
        assert!(ks > 3.0 && ks <= 3.0 + (h.len() as f64).ln() / KS_RHO && at.is_none());
        assert_eq!(Reduction::Ks.apply(&[0.25]), Some((0.25, None)));
        let d = [0.1, 0.2, 0.3, 0.4, 0.5];
        assert_eq!(Reduction::Max.tangent(&d, Some(1)), Some(0.2));
        assert_eq!(Reduction::StepAverage.tangent(&d, None), Some(1.5 / 4.0));
        assert_eq!(Reduction::Mean.tangent(&d, None), Some(0.3));
        for r in [
            Reduction::Max,
            Reduction::Min,
            Reduction::Mean,
            Reduction::StepAverage,
            Reduction::Last,
            Reduction::Ks,
        ] {
            assert_eq!(Reduction::parse(r.name()), Some(r));
        }
    }
}

//! Reproduction of a published study: our ground truth beside the published one, the shape
//! of each distribution against the published statements, and each published finding about
//! the methods with a verdict computed from the convergence data (`[reproduction]` of a
//! study file; the report's "Reproduction" section).
//!
//! The measures the findings are checked with:
//! - Runs to τ: a method reaches a tolerance τ on a risk measure of a QoI with N model runs
//!   when its relative error against the truth is at most τ at the budget that uses N runs
//!   and at every larger budget of that method in the study (∞ when it never stays there).
//!   A method beats another on a QoI when it needs fewer runs to τ on at least two of the
//!   three risk measures.
//! - At equal cost: a method underperforms another on a (QoI, measure) when, at each budget
//!   of the other, its own error at the smallest budget of at least as many runs is larger.
//! - Difficulty of a (QoI, measure): the median over the methods of the relative error at
//!   each method's largest budget.
//!
//! Errors smaller than the truth's own relative half-width are below what the truth can
//! resolve: they are shown as "< truth" and compare as equal.

use crate::results::{Checked, MethodRun, Reproduction, RunsTo, StudyResults, Verdict};
use serde::{Deserialize, Serialize};

/// Which way a distribution leans.
#[derive(Clone, Copy, Debug, Serialize, Deserialize, PartialEq, Eq)]
#[serde(rename_all = "snake_case")]
pub enum Tail {
    /// Left-tailed (negative skewness).
    Left,
    /// Right-tailed (positive skewness).
    Right,
}

/// One of the three risk measures every method reports per QoI (docs/design.md section 8).
#[derive(Clone, Copy, Debug, Serialize, Deserialize, PartialEq, Eq)]
#[serde(rename_all = "snake_case")]
pub enum Measure {
    /// Mean of the QoI.
    Mean,
    /// Standard deviation of the QoI.
    Std,
    /// 95th percentile.
    P95,
}

impl Measure {
    /// All three, in the order of [`crate::RiskMeasures::as_array`].
    pub const ALL: [Measure; 3] = [Measure::Mean, Measure::Std, Measure::P95];

    fn index(self) -> usize {
        self as usize
    }

    /// The name study files and reports use: `mean`, `std` or `p95`.
    pub fn name(self) -> &'static str {
        ["mean", "std", "p95"][self.index()]
    }
}

/// A published statement about the methods, in a form that can be checked.
#[derive(Clone, Debug, Serialize, Deserialize, PartialEq)]
#[serde(tag = "kind", rename_all = "snake_case", deny_unknown_fields)]
pub enum Test {
    /// At equal cost, `method` has the larger error than the other methods in most
    /// comparisons (module docs).
    Worst {
        /// The method, by its name in the study (`monte_carlo`, `nipc`, `kriging`, `udr`, `gudr`).
        method: String,
    },
    /// `better` beats `worse` on `qoi` (module docs).
    FewerRuns {
        /// The method said to need fewer runs, by its name in the study.
        better: String,
        /// The method it is compared with.
        worse: String,
        /// The QoI, by name.
        qoi: String,
    },
    /// The two methods give the same mean (relative difference ≤ 1e-6 at every shared
    /// budget, both QoIs).
    SameMean {
        /// The two methods, by their names in the study.
        methods: [String; 2],
    },
    /// At every shared budget, `better` has the smaller error on most of `measures` × QoIs.
    SmallerError {
        /// The method said to have the smaller error, by its name in the study.
        better: String,
        /// The method it is compared with.
        worse: String,
        /// The risk measures compared.
        measures: Vec<Measure>,
    },
    /// `measure` of `qoi` is the hardest: its median final error over the methods is the
    /// largest (module docs).
    Hardest {
        /// The QoI, by name.
        qoi: String,
        /// The risk measure claimed hardest on that QoI.
        measure: Measure,
    },
}

/// One finding: the published sentence and its test.
#[derive(Clone, Debug, Serialize, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct Finding {
    /// The claim as the publication makes it.
    pub claim: String,
    /// How it is checked.
    pub test: Test,
}

/// The `[reproduction]` table of a study file.
#[derive(Clone, Debug, Serialize, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct ReproductionSpec {
    /// Tolerance τ of the runs-to-τ measure (relative error).
    #[serde(default = "default_tolerance")]
    pub tolerance: f64,
    /// Published tail of each QoI's distribution.
    #[serde(default)]
    pub tails: std::collections::BTreeMap<String, Tail>,
    /// The published statements about the methods, each with its test
    /// (`[[reproduction.findings]]`).
    #[serde(default)]
    pub findings: Vec<Finding>,
}

fn default_tolerance() -> f64 {
    0.01
}

fn runs_of<'a>(r: &'a StudyResults, method: &str) -> Vec<&'a MethodRun> {
    let mut v: Vec<&MethodRun> = r
        .methods
        .iter()
        .filter(|m| m.method == method && m.error.is_none())
        .collect();
    v.sort_by_key(|m| m.runs);
    v
}

/// Runs to τ of `method` on (q, measure) (module docs).
fn runs_to(runs: &[&MethodRun], q: usize, k: usize, tol: f64) -> Option<usize> {
    let mut first = None;
    for m in runs {
        match m.relative_error.get(q).map(|e| e.as_array()[k]) {
            Some(e) if e <= tol => {
                first.get_or_insert(m.runs);
            }
            _ => first = None,
        }
    }
    first
}

/// Orders runs-to-τ with "never" above every number.
fn key(v: Option<usize>) -> usize {
    v.unwrap_or(usize::MAX)
}

fn show(v: Option<usize>, largest: usize) -> String {
    v.map(|n| n.to_string())
        .unwrap_or_else(|| format!("> {largest}"))
}

/// Evaluates `spec` on the results of a study.
pub fn evaluate(r: &StudyResults, spec: &ReproductionSpec) -> Reproduction {
    let tol = spec.tolerance;
    let nq = r.qois.len();
    let mut methods: Vec<String> = Vec::new();
    for m in &r.methods {
        if !methods.contains(&m.method) {
            methods.push(m.method.clone());
        }
    }
    let runs_to_all: Vec<RunsTo> = methods
        .iter()
        .map(|name| {
            let runs = runs_of(r, name);
            RunsTo {
                method: name.clone(),
                runs: (0..nq)
                    .map(|q| [0, 1, 2].map(|k| runs_to(&runs, q, k, tol)))
                    .collect(),
                largest: runs.last().map(|m| m.runs).unwrap_or(0),
            }
        })
        .collect();
    let find = |m: &str| runs_to_all.iter().find(|x| x.method == m);
    let qoi = |name: &str| r.qois.iter().position(|q| q == name);
    let tails = spec
        .tails
        .iter()
        .filter_map(|(name, tail)| {
            let q = qoi(name)?;
            let s = r.truth.shapes.get(q)?;
            let sign_sure = s
                .skewness_interval
                .map(|(lo, hi)| lo > 0.0 || hi < 0.0)
                .unwrap_or(true);
            let ours = if s.skewness > 0.0 {
                Tail::Right
            } else {
                Tail::Left
            };
            let verdict = if !sign_sure {
                Verdict::Undecided
            } else if ours == *tail {
                Verdict::Holds
            } else {
                Verdict::DoesNotHold
            };
            let interval = s
                .skewness_interval
                .map(|(lo, hi)| format!(" [{lo:.3}, {hi:.3}]"))
                .unwrap_or_default();
            Some(Checked {
                claim: format!(
                    "{name} is {}-tailed",
                    if *tail == Tail::Left { "left" } else { "right" }
                ),
                verdict,
                evidence: format!(
                    "skewness {:.3}{interval}, coefficient of variation {:.1} %",
                    s.skewness,
                    100.0 * s.cov
                ),
            })
        })
        .collect();
    let findings = spec
        .findings
        .iter()
        .map(|f| check(f, r, &runs_to_all, &find, &qoi, tol))
        .collect();
    Reproduction {
        tolerance: tol,
        runs_to: runs_to_all,
        tails,
        findings,
    }
}

fn undecided(f: &Finding, why: impl Into<String>) -> Checked {
    Checked {
        claim: f.claim.clone(),
        verdict: Verdict::Undecided,
        evidence: why.into(),
    }
}

fn check<'a>(
    f: &Finding,
    r: &StudyResults,
    all: &'a [RunsTo],
    find: &dyn Fn(&str) -> Option<&'a RunsTo>,
    qoi: &dyn Fn(&str) -> Option<usize>,
    tolerance: f64,
) -> Checked {
    let tol = format!("{} %", 100.0 * tolerance);
    match &f.test {
        Test::Worst { method } => {
            let mine = runs_of(r, method);
            if mine.is_empty() {
                return undecided(f, format!("no {method} runs"));
            }
            let (mut worse, mut cases) = (0, 0);
            let mut detail = Vec::new();
            for other in all.iter().filter(|o| o.method != *method) {
                let (mut w, mut c) = (0, 0);
                for b in runs_of(r, &other.method) {
                    // Our error at the smallest budget of at least as many runs.
                    let Some(a) = mine.iter().find(|a| a.runs >= b.runs) else {
                        continue;
                    };
                    for q in 0..r.qois.len() {
                        let h = r.truth.relative_half_widths(q);
                        // k is the risk measure (mean, std, p95) in `h` and in both errors.
                        #[allow(clippy::needless_range_loop)]
                        for k in 0..3 {
                            let (Some(ea), Some(eb)) =
                                (a.relative_error.get(q), b.relative_error.get(q))
                            else {
                                continue;
                            };
                            let (ea, eb) = (ea.as_array()[k].max(h[k]), eb.as_array()[k].max(h[k]));
                            if ea == eb {
                                continue;
                            }
                            c += 1;
                            if ea > eb {
                                w += 1;
                            }
                        }
                    }
                }
                detail.push(format!("than {} in {w} of {c}", other.method));
                worse += w;
                cases += c;
            }
            let verdict = if cases == 0 {
                Verdict::Undecided
            } else if 2 * worse > cases {
                Verdict::Holds
            } else {
                Verdict::DoesNotHold
            };
            Checked { claim: f.claim.clone(), verdict, evidence: format!("at equal or larger cost {method} has the larger error in {worse} of {cases} comparisons ({})", detail.join(", ")) }
        }
        Test::FewerRuns {
            better,
            worse,
            qoi: name,
        } => {
            let (Some(a), Some(b), Some(q)) = (find(better), find(worse), qoi(name)) else {
                return undecided(f, format!("needs {better}, {worse} and the QoI {name}"));
            };
            let (mut wins, mut losses, mut detail) = (0, 0, Vec::new());
            for k in 0..3 {
                let (x, y) = (key(a.runs[q][k]), key(b.runs[q][k]));
                if x < y {
                    wins += 1;
                } else if y < x {
                    losses += 1;
                }
                detail.push(format!(
                    "{}: {} vs {}",
                    Measure::ALL[k].name(),
                    show(a.runs[q][k], a.largest),
                    show(b.runs[q][k], b.largest)
                ));
            }
            let verdict = if wins >= 2 {
                Verdict::Holds
            } else if losses >= 2 {
                Verdict::DoesNotHold
            } else {
                Verdict::Undecided
            };
            Checked {
                claim: f.claim.clone(),
                verdict,
                evidence: format!(
                    "runs to {tol}, {better} vs {worse} on {name}: {}",
                    detail.join(", ")
                ),
            }
        }
        Test::SameMean { methods: [a, b] } => {
            let (ra, rb) = (runs_of(r, a), runs_of(r, b));
            let mut worst: f64 = 0.0;
            let mut shared = 0;
            for x in &ra {
                if let Some(y) = rb.iter().find(|y| y.budget == x.budget) {
                    shared += 1;
                    for q in 0..r.qois.len().min(x.risk.len()).min(y.risk.len()) {
                        worst = worst
                            .max((x.risk[q].mean - y.risk[q].mean).abs() / x.risk[q].mean.abs());
                    }
                }
            }
            if shared == 0 {
                return undecided(f, format!("no shared budget of {a} and {b}"));
            }
            let verdict = if worst <= 1e-6 {
                Verdict::Holds
            } else {
                Verdict::DoesNotHold
            };
            Checked { claim: f.claim.clone(), verdict, evidence: format!("largest relative difference of the means over {shared} shared budgets: {worst:.1e}") }
        }
        Test::SmallerError {
            better,
            worse,
            measures,
        } => {
            let (ra, rb) = (runs_of(r, better), runs_of(r, worse));
            let (mut wins, mut cases, mut detail) = (0, 0, Vec::new());
            let last_shared = ra
                .iter()
                .rev()
                .find(|x| rb.iter().any(|y| y.budget == x.budget))
                .map(|x| x.budget.clone());
            for x in &ra {
                let Some(y) = rb.iter().find(|y| y.budget == x.budget) else {
                    continue;
                };
                for (q, name) in r.qois.iter().enumerate() {
                    for m in measures {
                        let k = m.index();
                        let (Some(ex), Some(ey)) =
                            (x.relative_error.get(q), y.relative_error.get(q))
                        else {
                            continue;
                        };
                        let (ex, ey) = (ex.as_array()[k], ey.as_array()[k]);
                        // Both below the truth's resolution: no comparison.
                        let h = r.truth.relative_half_widths(q)[k];
                        if ex < h && ey < h {
                            continue;
                        }
                        cases += 1;
                        if ex < ey {
                            wins += 1;
                        }
                        if Some(&x.budget) == last_shared.as_ref() {
                            detail.push(format!("{name} {}: {ex:.1e} vs {ey:.1e}", m.name()));
                        }
                    }
                }
            }
            let verdict = if cases == 0 {
                Verdict::Undecided
            } else if 2 * wins > cases {
                Verdict::Holds
            } else {
                Verdict::DoesNotHold
            };
            let at = last_shared
                .map(|b| format!("; at {b}: "))
                .unwrap_or_default();
            Checked { claim: f.claim.clone(), verdict, evidence: format!("{better} has the smaller error in {wins} of {cases} cases (budget, QoI, measure){at}{}", detail.join(", ")) }
        }
        Test::Hardest { qoi: name, measure } => {
            let Some(q0) = qoi(name) else {
                return undecided(f, format!("no QoI {name}"));
            };
            let median = |q: usize, k: usize| {
                let h = r.truth.relative_half_widths(q)[k];
                let mut v: Vec<f64> = all
                    .iter()
                    .filter_map(|m| {
                        runs_of(r, &m.method)
                            .last()
                            .and_then(|run| run.relative_error.get(q))
                            .map(|e| e.as_array()[k].max(h))
                    })
                    .collect();
                v.sort_by(|a, b| a.total_cmp(b));
                v.get(v.len() / 2).copied().unwrap_or(f64::NAN)
            };
            let target = median(q0, measure.index());
            let mut table = Vec::new();
            let mut harder = 0;
            for (q, qn) in r.qois.iter().enumerate() {
                for k in 0..3 {
                    let m = median(q, k);
                    if (q, k) != (q0, measure.index()) && m > target {
                        harder += 1;
                    }
                    table.push(format!("{qn} {} {m:.1e}", Measure::ALL[k].name()));
                }
            }
            let verdict = if target.is_nan() {
                Verdict::Undecided
            } else if harder == 0 {
                Verdict::Holds
            } else {
                Verdict::DoesNotHold
            };
            Checked {
                claim: f.claim.clone(),
                verdict,
                evidence: format!("median final error over the methods: {}", table.join(", ")),
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::stats::RiskMeasures;

    fn run(runs: usize, err: f64) -> MethodRun {
        let e = RiskMeasures {
            mean: err,
            std: err,
            p95: err,
        };
        MethodRun {
            method: "m".into(),
            budget: format!("N={runs}"),
            runs,
            failed: 0,
            seconds: 0.0,
            risk: vec![e],
            relative_error: vec![e],
            error: None,
            sobol: None,
            exceedance: vec![],
        }
    }

    #[test]
    fn runs_to_tolerance_needs_every_larger_budget_within_it() {
        let runs = [
            run(10, 0.02),
            run(20, 0.005),
            run(30, 0.02),
            run(40, 0.004),
            run(50, 0.003),
        ];
        let refs: Vec<&MethodRun> = runs.iter().collect();
        assert_eq!(runs_to(&refs, 0, 0, 0.01), Some(40));
        assert_eq!(runs_to(&refs, 0, 0, 0.001), None);
        assert_eq!(runs_to(&refs, 0, 0, 0.05), Some(10));
    }
}

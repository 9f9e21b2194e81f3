//! Reproduction of a published study: our ground truth beside the published one, the shape
//! of each distribution against the published statements, and each published finding about
//! the methods with a verdict computed from the convergence data (`[reproduction]` of a
//! study file; the report's "Reproduction" section).
//!
//! The measure. A method reaches a tolerance τ on a risk measure of a QoI with N model runs
//! when its relative error against the truth is at most τ at the budget that uses N runs and
//! at every larger budget of that method in the study ("runs to τ"; ∞ when it never stays
//! there). A method beats another on a QoI when it needs fewer runs to τ on at least two of
//! the three risk measures. Errors smaller than the truth's own relative half-width are
//! below what the truth can resolve and are shown as "< truth".

use crate::study::{MethodRun, StudyResults};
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

/// A risk measure.
#[derive(Clone, Copy, Debug, Serialize, Deserialize, PartialEq, Eq)]
#[serde(rename_all = "snake_case")]
pub enum Measure {
    /// Mean.
    Mean,
    /// Standard deviation.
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

    /// Short name.
    pub fn name(self) -> &'static str {
        ["mean", "std", "p95"][self.index()]
    }
}

/// A published statement about the methods, in a form that can be checked.
#[derive(Clone, Debug, Serialize, Deserialize, PartialEq)]
#[serde(tag = "kind", rename_all = "snake_case", deny_unknown_fields)]
pub enum Test {
    /// `method` needs the most runs to τ on most (QoI, measure) pairs.
    Worst { method: String },
    /// `better` beats `worse` on `qoi` (module docs).
    FewerRuns { better: String, worse: String, qoi: String },
    /// The two methods give the same mean (relative difference ≤ 1e-6 at every shared
    /// budget, both QoIs).
    SameMean { methods: [String; 2] },
    /// At every shared budget, `better` has the smaller error on most of `measures` × QoIs.
    SmallerError { better: String, worse: String, measures: Vec<Measure> },
    /// `measure` of `qoi` is the hardest: it needs the most runs to τ, median over methods.
    Hardest { qoi: String, measure: Measure },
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
    /// Published findings.
    #[serde(default)]
    pub findings: Vec<Finding>,
}

fn default_tolerance() -> f64 {
    0.01
}

/// Verdict of a check.
#[derive(Clone, Copy, Debug, Serialize, Deserialize, PartialEq, Eq)]
#[serde(rename_all = "snake_case")]
pub enum Verdict {
    /// Our data support it.
    Holds,
    /// Our data contradict it.
    DoesNotHold,
    /// Our data cannot decide it (missing methods, ties, or the truth too coarse).
    Undecided,
}

impl Verdict {
    /// Text for the report.
    pub fn text(self) -> &'static str {
        match self {
            Verdict::Holds => "holds",
            Verdict::DoesNotHold => "does not hold",
            Verdict::Undecided => "undecided",
        }
    }
}

/// A finding with its verdict and the numbers behind it.
#[derive(Clone, Debug, Serialize, Deserialize, PartialEq)]
pub struct Checked {
    /// The claim.
    pub claim: String,
    /// The verdict.
    pub verdict: Verdict,
    /// What was compared.
    pub evidence: String,
}

/// Runs to τ of every method on every (QoI, measure): `None` = never within τ to the end.
#[derive(Clone, Debug, Serialize, Deserialize, PartialEq)]
pub struct RunsTo {
    /// Method name.
    pub method: String,
    /// `[qoi][measure]`.
    pub runs: Vec<[Option<usize>; 3]>,
    /// Largest budget of the method (runs).
    pub largest: usize,
}

/// Everything the reproduction section shows.
#[derive(Clone, Debug, Serialize, Deserialize, PartialEq)]
pub struct Reproduction {
    /// τ.
    pub tolerance: f64,
    /// Runs to τ per method.
    pub runs_to: Vec<RunsTo>,
    /// Tail statements with verdicts.
    pub tails: Vec<Checked>,
    /// Findings with verdicts.
    pub findings: Vec<Checked>,
}

fn runs_of<'a>(r: &'a StudyResults, method: &str) -> Vec<&'a MethodRun> {
    let mut v: Vec<&MethodRun> = r.methods.iter().filter(|m| m.method == method && m.error.is_none()).collect();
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
    v.map(|n| n.to_string()).unwrap_or_else(|| format!("> {largest}"))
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
                runs: (0..nq).map(|q| [0, 1, 2].map(|k| runs_to(&runs, q, k, tol))).collect(),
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
            let sign_sure = s.skewness_interval.map(|(lo, hi)| lo > 0.0 || hi < 0.0).unwrap_or(true);
            let ours = if s.skewness > 0.0 { Tail::Right } else { Tail::Left };
            let verdict = if !sign_sure {
                Verdict::Undecided
            } else if ours == *tail {
                Verdict::Holds
            } else {
                Verdict::DoesNotHold
            };
            let interval = s.skewness_interval.map(|(lo, hi)| format!(" [{lo:.3}, {hi:.3}]")).unwrap_or_default();
            Some(Checked {
                claim: format!("{name} is {}-tailed", if *tail == Tail::Left { "left" } else { "right" }),
                verdict,
                evidence: format!("skewness {:.3}{interval}, coefficient of variation {:.1} %", s.skewness, 100.0 * s.cov),
            })
        })
        .collect();
    let findings = spec.findings.iter().map(|f| check(f, r, &runs_to_all, &find, &qoi, tol)).collect();
    Reproduction { tolerance: tol, runs_to: runs_to_all, tails, findings }
}

fn undecided(f: &Finding, why: impl Into<String>) -> Checked {
    Checked { claim: f.claim.clone(), verdict: Verdict::Undecided, evidence: why.into() }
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
            let Some(m) = find(method) else { return undecided(f, format!("no {method} runs")) };
            let (mut worst, mut pairs, mut detail) = (0, 0, Vec::new());
            for (q, name) in r.qois.iter().enumerate() {
                for k in 0..3 {
                    let mine = key(m.runs[q][k]);
                    let others_max = all.iter().filter(|o| o.method != *method).map(|o| key(o.runs[q][k])).max();
                    let Some(om) = others_max else { continue };
                    pairs += 1;
                    if mine >= om && !(mine == usize::MAX && om == usize::MAX) {
                        worst += 1;
                    }
                    detail.push(format!("{name} {}: {}", Measure::ALL[k].name(), show(m.runs[q][k], m.largest)));
                }
            }
            let verdict = if pairs == 0 {
                Verdict::Undecided
            } else if 2 * worst > pairs {
                Verdict::Holds
            } else {
                Verdict::DoesNotHold
            };
            Checked { claim: f.claim.clone(), verdict, evidence: format!("{method} needs the most runs to {tol} on {worst} of {pairs} pairs ({})", detail.join("; ")) }
        }
        Test::FewerRuns { better, worse, qoi: name } => {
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
                detail.push(format!("{}: {} vs {}", Measure::ALL[k].name(), show(a.runs[q][k], a.largest), show(b.runs[q][k], b.largest)));
            }
            let verdict = if wins >= 2 {
                Verdict::Holds
            } else if losses >= 2 {
                Verdict::DoesNotHold
            } else {
                Verdict::Undecided
            };
            Checked { claim: f.claim.clone(), verdict, evidence: format!("runs to {tol}, {better} vs {worse} on {name}: {}", detail.join(", ")) }
        }
        Test::SameMean { methods: [a, b] } => {
            let (ra, rb) = (runs_of(r, a), runs_of(r, b));
            let mut worst: f64 = 0.0;
            let mut shared = 0;
            for x in &ra {
                if let Some(y) = rb.iter().find(|y| y.budget == x.budget) {
                    shared += 1;
                    for q in 0..r.qois.len().min(x.risk.len()).min(y.risk.len()) {
                        worst = worst.max((x.risk[q].mean - y.risk[q].mean).abs() / x.risk[q].mean.abs());
                    }
                }
            }
            if shared == 0 {
                return undecided(f, format!("no shared budget of {a} and {b}"));
            }
            let verdict = if worst <= 1e-6 { Verdict::Holds } else { Verdict::DoesNotHold };
            Checked { claim: f.claim.clone(), verdict, evidence: format!("largest relative difference of the means over {shared} shared budgets: {worst:.1e}") }
        }
        Test::SmallerError { better, worse, measures } => {
            let (ra, rb) = (runs_of(r, better), runs_of(r, worse));
            let (mut wins, mut cases, mut detail) = (0, 0, Vec::new());
            for x in &ra {
                let Some(y) = rb.iter().find(|y| y.budget == x.budget) else { continue };
                for (q, name) in r.qois.iter().enumerate() {
                    for m in measures {
                        let k = m.index();
                        let (Some(ex), Some(ey)) = (x.relative_error.get(q), y.relative_error.get(q)) else { continue };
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
                        detail.push(format!("{} {name} {}: {ex:.1e} vs {ey:.1e}", x.budget, m.name()));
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
            Checked { claim: f.claim.clone(), verdict, evidence: format!("{better} has the smaller error in {wins} of {cases} cases ({})", detail.join("; ")) }
        }
        Test::Hardest { qoi: name, measure } => {
            let Some(q0) = qoi(name) else { return undecided(f, format!("no QoI {name}")) };
            let median = |q: usize, k: usize| {
                let mut v: Vec<usize> = all.iter().map(|m| key(m.runs[q][k])).collect();
                v.sort_unstable();
                v.get(v.len() / 2).copied().unwrap_or(0)
            };
            let target = median(q0, measure.index());
            let mut harder = Vec::new();
            for (q, qn) in r.qois.iter().enumerate() {
                for k in 0..3 {
                    if (q, k) != (q0, measure.index()) && median(q, k) > target {
                        harder.push(format!("{qn} {}", Measure::ALL[k].name()));
                    }
                }
            }
            let shown = |v: usize| if v == usize::MAX { "never".to_string() } else { v.to_string() };
            let verdict = if harder.is_empty() { Verdict::Holds } else { Verdict::DoesNotHold };
            let others = if harder.is_empty() { "no other measure needs more".to_string() } else { format!("harder: {}", harder.join(", ")) };
            Checked { claim: f.claim.clone(), verdict, evidence: format!("median runs to {tol} over the methods: {} ({others})", shown(target)) }
        }
    }
}

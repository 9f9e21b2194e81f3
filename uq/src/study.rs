//! The study driver: a TOML study file (inputs, QoIs, methods with their budgets for the
//! convergence study, ground-truth settings, seed) run over a [`Model`] through the
//! resumable [`Engine`]. [`Study::default`] is the paper's study (its sections 2.3 and 3;
//! docs/design.md section 8) on the paper case ([`Study::paper`]); [`Study::baseline`] the
//! same study on the baseline case.

use crate::design::{derive_seed, DesignKind};
use crate::dist::{Distribution, Input};
use crate::engine::{Engine, EngineCounts};
use crate::error::UqError;
use crate::gudr::gudr;
use crate::kriging::{kriging, KrigingSettings};
use crate::mc::{monte_carlo, McSettings};
use crate::model::Model;
use crate::nipc::{default_runs, nipc, NipcSettings};
use crate::reproduction::{Finding, Measure, Reproduction, ReproductionSpec, Tail, Test};
use crate::stats::RiskMeasures;
pub use crate::truth::{GroundTruth, TruthChoice, TruthResults};
use crate::udr::{udr, UdrSettings};
use serde::{Deserialize, Serialize};
use std::path::Path;
use std::time::Instant;

/// Reference risk measures of one QoI from the literature, shown beside ours.
#[derive(Clone, Debug, Serialize, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct PaperReference {
    /// QoI name.
    pub qoi: String,
    /// Unit.
    #[serde(default)]
    pub unit: Option<String>,
    /// Mean.
    pub mean: f64,
    /// Standard deviation.
    pub std: f64,
    /// 95th percentile.
    pub p95: f64,
}

/// Monte Carlo budgets.
#[derive(Clone, Debug, Serialize, Deserialize, PartialEq)]
#[serde(deny_unknown_fields, default)]
pub struct McStudy {
    /// Run counts of the convergence study.
    pub runs: Vec<usize>,
    /// Design (plain Monte Carlo).
    pub design: DesignKind,
}
impl Default for McStudy {
    fn default() -> Self {
        McStudy {
            runs: vec![16, 32, 64, 128, 256, 512, 1024, 2048],
            design: DesignKind::MonteCarlo,
        }
    }
}

/// NIPC budgets.
#[derive(Clone, Debug, Serialize, Deserialize, PartialEq)]
#[serde(deny_unknown_fields, default)]
pub struct NipcStudy {
    /// Total orders p; each uses 2·C(d+p, p) runs unless `oversampling` says otherwise.
    pub orders: Vec<usize>,
    /// Runs = oversampling · C(d+p, p).
    pub oversampling: f64,
    /// Design of the regression runs.
    pub design: DesignKind,
}
impl Default for NipcStudy {
    fn default() -> Self {
        NipcStudy {
            orders: (1..=6).collect(),
            oversampling: 2.0,
            design: DesignKind::Sobol,
        }
    }
}

/// Kriging budgets.
#[derive(Clone, Debug, Serialize, Deserialize, PartialEq)]
#[serde(deny_unknown_fields, default)]
pub struct KrigingStudy {
    /// Training run counts.
    pub runs: Vec<usize>,
    /// Design of the training runs.
    pub design: DesignKind,
    /// Random starts of the likelihood optimisation.
    pub n_start: usize,
}
impl Default for KrigingStudy {
    fn default() -> Self {
        KrigingStudy {
            runs: vec![10, 20, 30, 40, 60, 80, 100, 120],
            design: DesignKind::LatinHypercube,
            n_start: crate::kriging::DEFAULT_STARTS,
        }
    }
}

/// UDR or GUDR budgets.
#[derive(Clone, Debug, Serialize, Deserialize, PartialEq)]
#[serde(deny_unknown_fields, default)]
pub struct UdrStudy {
    /// Gauss points per input.
    pub nodes: Vec<usize>,
}
impl Default for UdrStudy {
    fn default() -> Self {
        UdrStudy {
            nodes: vec![3, 5, 7, 9],
        }
    }
}

/// A study: what to compute and how much to spend.
#[derive(Clone, Debug, Serialize, Deserialize, PartialEq)]
#[serde(deny_unknown_fields)]
pub struct Study {
    /// Title for the report.
    #[serde(default = "default_title")]
    pub title: String,
    /// Seed of every design (methods and budgets derive their own from it).
    pub seed: u64,
    /// Uncertain inputs (used to build models that take them, e.g. `command:`; an analytic
    /// model brings its own).
    pub inputs: Vec<Input>,
    /// QoI names (likewise).
    pub qois: Vec<String>,
    /// Whether the model provides gradients (for `command:` models; GUDR needs them).
    #[serde(default)]
    pub gradients: bool,
    /// Points sampled on surrogates for the percentile.
    #[serde(default = "default_samples")]
    pub percentile_samples: usize,
    /// Ground truth.
    #[serde(default)]
    pub ground_truth: GroundTruth,
    /// Monte Carlo (absent = skipped).
    #[serde(default)]
    pub monte_carlo: Option<McStudy>,
    /// NIPC.
    #[serde(default)]
    pub nipc: Option<NipcStudy>,
    /// Kriging.
    #[serde(default)]
    pub kriging: Option<KrigingStudy>,
    /// UDR.
    #[serde(default)]
    pub udr: Option<UdrStudy>,
    /// GUDR.
    #[serde(default)]
    pub gudr: Option<UdrStudy>,
    /// Literature values shown beside ours.
    #[serde(default)]
    pub paper_reference: Vec<PaperReference>,
    /// The co-simulation behind `--model cosim` (system files, parameter and QoI mapping).
    #[serde(default)]
    pub cosim: Option<crate::cosim::CosimSpec>,
    /// The published study this one reproduces: tails and findings to check.
    #[serde(default)]
    pub reproduction: Option<ReproductionSpec>,
}

fn default_title() -> String {
    "gust-uq study".into()
}
fn default_samples() -> usize {
    100_000
}

impl Default for Study {
    /// The paper's study on the paper case ([`Study::paper`]).
    fn default() -> Self {
        Study::paper()
    }
}

fn finding(claim: &str, test: Test) -> Finding {
    Finding {
        claim: claim.into(),
        test,
    }
}

impl Study {
    /// The paper's study (its sections 2.3 and 3) on the paper case
    /// (`examples/lpc_gust/paper/`): three uniform inputs, two QoIs, the five methods, a
    /// ground truth of 32768 direct runs in 16 scramblings and kriging on 500 runs, the
    /// paper's six numbers, tails and findings to check.
    pub fn paper() -> Self {
        let findings = vec![
            finding(
                "Monte Carlo underperforms the other methods",
                Test::Worst {
                    method: "monte_carlo".into(),
                },
            ),
            finding(
                "kriging outperforms NIPC on the maximum tip displacement",
                Test::FewerRuns {
                    better: "kriging".into(),
                    worse: "nipc".into(),
                    qoi: "max_tip_displacement".into(),
                },
            ),
            finding(
                "NIPC outperforms kriging on the average strain energy",
                Test::FewerRuns {
                    better: "nipc".into(),
                    worse: "kriging".into(),
                    qoi: "avg_strain_energy".into(),
                },
            ),
            finding(
                "UDR and GUDR give the same mean",
                Test::SameMean {
                    methods: ["udr".into(), "gudr".into()],
                },
            ),
            finding(
                "GUDR improves on UDR for the standard deviation and the 95th percentile",
                Test::SmallerError {
                    better: "gudr".into(),
                    worse: "udr".into(),
                    measures: vec![Measure::Std, Measure::P95],
                },
            ),
            finding(
                "the 95th percentile of the average strain energy is the hardest to estimate",
                Test::Hardest {
                    qoi: "avg_strain_energy".into(),
                    measure: Measure::P95,
                },
            ),
        ];
        let tails = [
            ("max_tip_displacement".to_string(), Tail::Left),
            ("avg_strain_energy".to_string(), Tail::Right),
        ]
        .into_iter()
        .collect();
        Study {
            title: "Gust response of the Lift-Plus-Cruise wing, paper case: five non-intrusive UQ methods".into(),
            ground_truth: GroundTruth { sobol_runs: 32768, replicates: 16, ..GroundTruth::default() },
            cosim: Some(crate::cosim::CosimSpec::paper()),
            reproduction: Some(ReproductionSpec { tolerance: 0.01, tails, findings }),
            ..Study::baseline()
        }
    }

    /// The same study on this project's baseline case (`examples/lpc_gust/`): 4096 direct
    /// runs in one Sobol design, no reproduction checks.
    pub fn baseline() -> Self {
        let u = |name: &str, lower: f64, upper: f64, unit: &str| Input {
            name: name.into(),
            distribution: Distribution::Uniform { lower, upper },
            unit: Some(unit.into()),
        };
        Study {
            title: "Gust response of the Lift-Plus-Cruise wing, baseline case: five non-intrusive UQ methods".into(),
            seed: 2024,
            inputs: vec![u("V_inf", 40.0, 60.0, "m/s"), u("l_g", 4.0, 8.0, "m"), u("Vp", 5.0, 15.0, "m/s")],
            qois: vec!["max_tip_displacement".into(), "avg_strain_energy".into()],
            gradients: true,
            percentile_samples: 100_000,
            ground_truth: GroundTruth::default(),
            monte_carlo: Some(McStudy::default()),
            nipc: Some(NipcStudy::default()),
            kriging: Some(KrigingStudy::default()),
            udr: Some(UdrStudy::default()),
            gudr: Some(UdrStudy::default()),
            paper_reference: vec![
                PaperReference { qoi: "max_tip_displacement".into(), unit: Some("m".into()), mean: 0.0843, std: 0.0179, p95: 0.111 },
                PaperReference { qoi: "avg_strain_energy".into(), unit: Some("J".into()), mean: 208.0, std: 60.9, p95: 313.0 },
            ],
            cosim: Some(crate::cosim::CosimSpec::lpc_gust()),
            reproduction: None,
        }
    }
}

/// One method at one budget.
#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct MethodRun {
    /// `monte_carlo`, `nipc`, `kriging`, `udr`, `gudr`.
    pub method: String,
    /// The budget parameter as set (runs, order p or nodes n).
    pub budget: String,
    /// Model runs the method used.
    pub runs: usize,
    /// Failed runs among them.
    pub failed: usize,
    /// Wall time of the method (s), runs included.
    pub seconds: f64,
    /// Risk measures per QoI (empty when the method failed).
    pub risk: Vec<RiskMeasures>,
    /// Relative errors per QoI against the chosen truth.
    pub relative_error: Vec<RiskMeasures>,
    /// Why the method failed at this budget, if it did.
    pub error: Option<String>,
}

/// Everything a study produced.
#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct StudyResults {
    /// Title.
    pub title: String,
    /// Inputs of the model.
    pub inputs: Vec<Input>,
    /// QoI names.
    pub qois: Vec<String>,
    /// Ground truth.
    pub truth: TruthResults,
    /// Every method at every budget.
    pub methods: Vec<MethodRun>,
    /// Literature values.
    pub paper_reference: Vec<PaperReference>,
    /// Engine counters (resumed, executed, failed, reused runs).
    pub counts: EngineCounts,
    /// Wall time of the study (s).
    pub wall_seconds: f64,
    /// The reproduction checks, when the study file asks for them.
    #[serde(default)]
    pub reproduction: Option<Reproduction>,
}

impl Study {
    /// Parses a study from TOML text.
    pub fn from_toml(text: &str) -> Result<Study, UqError> {
        let s: Study = toml::from_str(text)
            .map_err(|e| UqError::Study(format!("cannot parse study file: {e}")))?;
        s.validate()?;
        Ok(s)
    }

    /// The study as TOML text (`gust-uq example-study` prints the default one).
    pub fn to_toml(&self) -> String {
        toml::to_string_pretty(self).unwrap_or_else(|e| format!("# cannot serialise study: {e}\n"))
    }

    /// Checks settings that can be checked without a model.
    pub fn validate(&self) -> Result<(), UqError> {
        for i in &self.inputs {
            i.distribution.validate(&i.name)?;
        }
        self.ground_truth.validate()?;
        if self.percentile_samples < 1000 {
            return Err(UqError::setting(
                "percentile_samples",
                self.percentile_samples,
                "use at least 1000",
            ));
        }
        if let Some(k) = &self.kriging {
            if let Some(&r) = k.runs.iter().find(|&&r| r < 3) {
                return Err(UqError::setting("kriging.runs", r, "needs at least 3"));
            }
        }
        if let Some(n) = &self.nipc {
            #[allow(clippy::neg_cmp_op_on_partial_ord)] // refuses NaN as well as values below 1
            if !(n.oversampling >= 1.0) {
                return Err(UqError::setting(
                    "nipc.oversampling",
                    n.oversampling,
                    "must be ≥ 1",
                ));
            }
        }
        Ok(())
    }

    /// Runs the study over `model`, recording runs to `out_dir/runs.jsonl` (resuming from
    /// it), and returns the results. `exact` are known exact risk measures (analytic
    /// models). The report is written by [`crate::report::write_report`].
    pub fn run(
        &self,
        model: &dyn Model,
        out_dir: &Path,
        threads: usize,
        exact: Option<Vec<RiskMeasures>>,
    ) -> Result<StudyResults, UqError> {
        self.validate()?;
        let t0 = Instant::now();
        std::fs::create_dir_all(out_dir)
            .map_err(|e| UqError::io("create output folder", out_dir, e))?;
        let engine = Engine::with_results_file(model, &out_dir.join("runs.jsonl"), threads)?;
        let inputs = model.inputs().to_vec();
        let qois = model.qoi_names().to_vec();
        let d = inputs.len();
        let ps = self.percentile_samples;
        let log = |msg: String| eprintln!("[gust-uq {:>7.1} s] {msg}", t0.elapsed().as_secs_f64());

        // Ground truth: direct scrambled-Sobol runs with intervals.
        let gt = &self.ground_truth;
        let mut truth_results = crate::truth::sobol_truth(&engine, gt, self.seed)?;
        log(format!(
            "ground truth: {} Sobol runs in {} scrambling(s) ({} failed)",
            gt.sobol_runs, gt.replicates, truth_results.sobol_failed
        ));
        let kriging_truth = if gt.kriging_runs > 0 {
            let r = kriging(
                &engine,
                &KrigingSettings {
                    runs: gt.kriging_runs,
                    design: DesignKind::LatinHypercube,
                    n_start: crate::kriging::DEFAULT_STARTS,
                    percentile_samples: ps,
                    seed: derive_seed(self.seed, "truth-kriging"),
                },
            )?;
            log(format!("ground truth: kriging on {} runs", gt.kriging_runs));
            Some(r.risk)
        } else {
            None
        };
        let used = match gt.reference {
            TruthChoice::Exact if exact.is_none() => {
                return Err(UqError::Study(
                    "ground_truth.reference = \"exact\" but the model has no exact values".into(),
                ))
            }
            TruthChoice::Kriging if kriging_truth.is_none() => {
                return Err(UqError::Study(
                    "ground_truth.reference = \"kriging\" needs kriging_runs > 0".into(),
                ))
            }
            c => c,
        };
        let truth: Vec<RiskMeasures> = match used {
            TruthChoice::Sobol => truth_results.sobol.clone(),
            TruthChoice::Kriging => kriging_truth.clone().unwrap_or_default(),
            TruthChoice::Exact => exact.clone().unwrap_or_default(),
        };

        let mut methods = Vec::new();
        let mut record = |method: &str,
                          budget: String,
                          t: Instant,
                          res: Result<(Vec<RiskMeasures>, usize, usize), UqError>,
                          fallback_runs: usize| {
            let seconds = t.elapsed().as_secs_f64();
            let run = match res {
                Ok((risk, runs, failed)) => {
                    let relative_error = risk
                        .iter()
                        .zip(&truth)
                        .map(|(r, t)| r.relative_errors(t))
                        .collect();
                    MethodRun {
                        method: method.into(),
                        budget,
                        runs,
                        failed,
                        seconds,
                        risk,
                        relative_error,
                        error: None,
                    }
                }
                Err(e) => MethodRun {
                    method: method.into(),
                    budget,
                    runs: fallback_runs,
                    failed: 0,
                    seconds,
                    risk: vec![],
                    relative_error: vec![],
                    error: Some(e.to_string()),
                },
            };
            log(format!(
                "{} {}: {} runs, {:.2} s{}",
                run.method,
                run.budget,
                run.runs,
                run.seconds,
                run.error
                    .as_ref()
                    .map(|e| format!(" — failed: {e}"))
                    .unwrap_or_default()
            ));
            methods.push(run);
        };
        if let Some(m) = &self.monte_carlo {
            for &n in &m.runs {
                let t = Instant::now();
                let r = monte_carlo(
                    &engine,
                    &McSettings {
                        runs: n,
                        design: m.design,
                        confidence: gt.confidence,
                        bootstrap: 200,
                        seed: derive_seed(self.seed, "monte_carlo"),
                    },
                );
                record(
                    "monte_carlo",
                    format!("N={n}"),
                    t,
                    r.map(|r| (r.risk, r.runs, r.failed)),
                    n,
                );
            }
        }
        if let Some(m) = &self.nipc {
            for &p in &m.orders {
                let t = Instant::now();
                let runs =
                    ((m.oversampling * default_runs(d, p) as f64 / 2.0).ceil() as usize).max(1);
                let r = nipc(
                    &engine,
                    &NipcSettings {
                        order: p,
                        runs: Some(runs),
                        design: m.design,
                        percentile_samples: ps,
                        seed: derive_seed(self.seed, "nipc"),
                    },
                );
                record(
                    "nipc",
                    format!("p={p}"),
                    t,
                    r.map(|r| (r.risk, r.runs, r.failed)),
                    runs,
                );
            }
        }
        if let Some(m) = &self.kriging {
            for &n in &m.runs {
                let t = Instant::now();
                let r = kriging(
                    &engine,
                    &KrigingSettings {
                        runs: n,
                        design: m.design,
                        n_start: m.n_start,
                        percentile_samples: ps,
                        seed: derive_seed(self.seed, "kriging"),
                    },
                );
                record(
                    "kriging",
                    format!("N={n}"),
                    t,
                    r.map(|r| (r.risk, r.runs, r.failed)),
                    n,
                );
            }
        }
        if let Some(m) = &self.udr {
            for &n in &m.nodes {
                let t = Instant::now();
                let r = udr(
                    &engine,
                    &UdrSettings {
                        nodes: n,
                        percentile_samples: ps,
                        seed: derive_seed(self.seed, "udr"),
                    },
                );
                record(
                    "udr",
                    format!("n={n}"),
                    t,
                    r.map(|r| (r.risk, r.runs, 0)),
                    d * (n - 1) + 1,
                );
            }
        }
        if let Some(m) = &self.gudr {
            for &n in &m.nodes {
                let t = Instant::now();
                let r = gudr(
                    &engine,
                    &UdrSettings {
                        nodes: n,
                        percentile_samples: ps,
                        seed: derive_seed(self.seed, "udr"),
                    },
                );
                record(
                    "gudr",
                    format!("n={n}"),
                    t,
                    r.map(|r| (r.risk, r.runs, 0)),
                    d * (n - 1) + 1,
                );
            }
        }
        let counts = engine.counts();
        log(format!(
            "done: {} runs executed now, {} resumed from file, {} failed",
            counts.executed, counts.resumed, counts.failed
        ));
        Ok(StudyResults {
            title: self.title.clone(),
            inputs,
            qois,
            truth: {
                truth_results.kriging = kriging_truth;
                truth_results.exact = exact;
                truth_results.used = used;
                truth_results
            },
            methods,
            paper_reference: self.paper_reference.clone(),
            counts,
            wall_seconds: t0.elapsed().as_secs_f64(),
            reproduction: None,
        })
        .map(|mut r| {
            r.reproduction = self
                .reproduction
                .as_ref()
                .map(|spec| crate::reproduction::evaluate(&r, spec));
            r
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn default_study_round_trips_through_toml() {
        let s = Study::default();
        let text = s.to_toml();
        let back = Study::from_toml(&text).unwrap();
        assert_eq!(back, s);
        assert!(Study::from_toml("seed = 1\ninputs = []\nqois = []\nbogus = 3").is_err());
    }
}

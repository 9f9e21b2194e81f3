//! The study driver: a TOML study file (inputs, QoIs, methods with their budgets for the
//! convergence study, ground-truth settings, seed) run over a [`Model`] through the
//! resumable [`Engine`]. [`Study::default`] is the paper's study (its sections 2.3 and 3;
//! docs/design.md section 8) on the paper case ([`Study::paper`]); [`Study::baseline`] the
//! same study on the baseline case.

use crate::design::{derive_seed, DesignKind};
use crate::dist::Input;
use crate::engine::Engine;
use crate::error::UqError;
use crate::exceedance::{Exceedance, Threshold};
use crate::gudr::gudr;
use crate::kriging::{kriging, KrigingSettings};
use crate::mc::{monte_carlo, McSettings};
use crate::model::Model;
use crate::nipc::{default_runs, nipc, NipcSettings};
use crate::poly::PolynomialChaos;
use crate::reproduction::ReproductionSpec;
use crate::results::{Discretisation, MethodRun, PaperReference, StudyResults};
use crate::sensitivity::{pce_indices, SobolIndices};
use crate::stats::RiskMeasures;
pub use crate::truth::{GroundTruth, TruthChoice, TruthResults};
use crate::udr::{udr, UdrSettings};
use serde::{Deserialize, Serialize};
use std::path::Path;
use std::time::Instant;

/// The Monte Carlo part of a study (`[monte_carlo]`): run counts and design.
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

/// The NIPC part of a study (`[nipc]`): the orders fitted, the run count per order and the
/// design.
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

/// The kriging part of a study (`[kriging]`): training-run counts, design and likelihood
/// starts.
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

/// The UDR or GUDR part of a study (`[udr]`, `[gudr]`): Gauss points per input.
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
    /// Pearson correlation matrix of the inputs (row and column per input, in order);
    /// absent = independent inputs. Sampled through a Gaussian copula whose normal-space
    /// correlation is adjusted to give this one ([`crate::copula`]). UDR and GUDR refuse it.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub correlation: Option<Vec<Vec<f64>>>,
    /// Points sampled on surrogates for the percentile.
    #[serde(default = "default_samples")]
    pub percentile_samples: usize,
    /// How the ground truth is computed (`[ground_truth]`).
    #[serde(default)]
    pub ground_truth: GroundTruth,
    /// Monte Carlo (absent = skipped).
    #[serde(default)]
    pub monte_carlo: Option<McStudy>,
    /// NIPC by regression (absent = skipped).
    #[serde(default)]
    pub nipc: Option<NipcStudy>,
    /// Kriging (absent = skipped).
    #[serde(default)]
    pub kriging: Option<KrigingStudy>,
    /// Univariate dimension reduction (absent = skipped).
    #[serde(default)]
    pub udr: Option<UdrStudy>,
    /// Gradient-enhanced UDR (absent = skipped; needs a model with gradients).
    #[serde(default)]
    pub gudr: Option<UdrStudy>,
    /// Monte Carlo Sobol' indices on the Saltelli scheme (absent = only the indices of the
    /// NIPC expansions, which cost no run).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub sensitivity: Option<SensitivityStudy>,
    /// Literature values shown beside ours.
    #[serde(default)]
    pub paper_reference: Vec<PaperReference>,
    /// The model's discretisation and its estimated error, shown beside the truth.
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub discretisation: Option<Discretisation>,
    /// The co-simulation behind `--model cosim` (system files, parameter and QoI mapping).
    #[serde(default)]
    pub cosim: Option<crate::cosim::CosimSpec>,
    /// The published study this one reproduces: tails and findings to check.
    #[serde(default)]
    pub reproduction: Option<ReproductionSpec>,
    /// Where the runs execute (absent: on this machine).
    #[serde(default, skip_serializing_if = "Option::is_none")]
    pub executor: Option<crate::executor::ExecutorSettings>,
    /// Thresholds whose exceedance probabilities every method reports.
    #[serde(default, skip_serializing_if = "Vec::is_empty")]
    pub thresholds: Vec<Threshold>,
}

/// Settings of the Monte Carlo Sobol' indices (`[sensitivity]`).
#[derive(Clone, Debug, Serialize, Deserialize, PartialEq)]
#[serde(deny_unknown_fields, default)]
pub struct SensitivityStudy {
    /// Base sample size N of the Saltelli scheme: N (d + 2) runs, separate from every
    /// other design of the study.
    pub saltelli_runs: usize,
    /// Bootstrap resamples of the intervals (at the ground truth's confidence).
    pub bootstrap: usize,
}
impl Default for SensitivityStudy {
    fn default() -> Self {
        SensitivityStudy {
            saltelli_runs: 1024,
            bootstrap: 500,
        }
    }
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

impl Study {
    /// The paper's study (its sections 2.3 and 3) on the paper case
    /// (`examples/lpc_gust/paper/`): three uniform inputs, two QoIs, the five methods, a
    /// ground truth of 32768 direct runs in 16 scramblings and kriging on 500 runs, the
    /// paper's six numbers, tails and findings to check. Read from the case's study file
    /// ([`crate::cases::PAPER_STUDY`]), which a test parses.
    pub fn paper() -> Self {
        Study::from_toml(crate::cases::PAPER_STUDY)
            .expect("examples/lpc_gust/paper/study.toml is a valid study (tested)")
    }

    /// The same study on this project's baseline case (`examples/lpc_gust/`): 4096 direct
    /// runs in one Sobol design, no reproduction checks. Read from the case's study file
    /// ([`crate::cases::BASELINE_STUDY`]).
    pub fn baseline() -> Self {
        Study::from_toml(crate::cases::BASELINE_STUDY)
            .expect("examples/lpc_gust/study.toml is a valid study (tested)")
    }
}

/// What a method returned at one budget, for the study's record.
struct Outcome {
    risk: Vec<RiskMeasures>,
    runs: usize,
    failed: usize,
    /// Values `[qoi][point]` of the runs (MC) or of the sampled surrogate.
    samples: Vec<Vec<f64>>,
    /// Whether `samples` are direct runs (intervals for the exceedance).
    direct: bool,
    sobol: Option<Vec<SobolIndices>>,
}

impl Study {
    /// Drops the thresholds on QoIs that `qois` (a model's) does not have, and returns them:
    /// the built-in default study names the paper case's QoIs, and `gust-uq study --model
    /// analytic:ishigami` runs it on a model whose only QoI is `ishigami`.
    pub fn drop_thresholds_without(&mut self, qois: &[String]) -> Vec<Threshold> {
        let (kept, dropped) = std::mem::take(&mut self.thresholds)
            .into_iter()
            .partition(|t| qois.contains(&t.qoi));
        self.thresholds = kept;
        dropped
    }

    /// Parses a study from TOML text.
    pub fn from_toml(text: &str) -> Result<Study, UqError> {
        let s: Study = toml::from_str(text).map_err(|e| UqError::StudyFile {
            reason: e.to_string(),
        })?;
        s.validate()?;
        Ok(s)
    }

    /// The study as TOML text (`gust-uq example-study` prints the default one).
    pub fn to_toml(&self) -> String {
        toml::to_string_pretty(self).unwrap_or_else(|e| format!("# cannot serialise study: {e}\n"))
    }

    /// Checks every value of the study file that can be checked without a model, so that
    /// a bad one is refused before any run is spent.
    pub fn validate(&self) -> Result<(), UqError> {
        for i in &self.inputs {
            i.distribution.validate(&i.name)?;
        }
        self.ground_truth.validate()?;
        if let Some(e) = &self.executor {
            e.validate()?;
        }
        if self.percentile_samples < 1000 {
            return Err(UqError::setting(
                "percentile_samples",
                self.percentile_samples,
                "use at least 1000",
            ));
        }
        let each = |key: &str, values: &[usize], min: usize, reason: &str| match values
            .iter()
            .find(|&&v| v < min)
        {
            Some(&v) => Err(UqError::setting(key, v, reason)),
            None => Ok(()),
        };
        if let Some(m) = &self.monte_carlo {
            each("monte_carlo.runs", &m.runs, 2, "needs at least 2 runs")?;
        }
        if let Some(k) = &self.kriging {
            each("kriging.runs", &k.runs, 3, "needs at least 3")?;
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
        for (key, m) in [("udr", &self.udr), ("gudr", &self.gudr)] {
            if let Some(m) = m {
                each(
                    &format!("{key}.nodes"),
                    &m.nodes,
                    1,
                    "needs at least 1 Gauss point per input",
                )?;
                if self.correlation.is_some() && !m.nodes.is_empty() {
                    return Err(UqError::Correlated {
                        method: key.to_uppercase(),
                    });
                }
            }
        }
        if let Some(c) = &self.sensitivity {
            if c.saltelli_runs < 2 {
                return Err(UqError::setting(
                    "sensitivity.saltelli_runs",
                    c.saltelli_runs,
                    "needs at least 2",
                ));
            }
            if c.bootstrap < 1 {
                return Err(UqError::setting(
                    "sensitivity.bootstrap",
                    c.bootstrap,
                    "needs at least 1",
                ));
            }
        }
        for t in &self.thresholds {
            if !self.qois.is_empty() && !self.qois.contains(&t.qoi) {
                return Err(UqError::setting(
                    "thresholds.qoi",
                    &t.qoi,
                    &format!("not a QoI of the study ({})", self.qois.join(", ")),
                ));
            }
            if !t.value.is_finite() {
                return Err(UqError::setting(
                    "thresholds.value",
                    t.value,
                    "must be finite",
                ));
            }
            if t.importance_runs == 1 {
                return Err(UqError::setting(
                    "thresholds.importance_runs",
                    1,
                    "use 0 (none) or at least 2",
                ));
            }
        }
        if let Some(c) = &self.correlation {
            crate::copula::Nataf::new(&self.inputs, c)?;
        }
        Ok(())
    }

    /// Runs the study over `model`, recording runs to `out_dir/runs.jsonl` (resuming from
    /// it), and returns the results. `exact` are known exact risk measures (analytic
    /// models). The report is written by [`crate::report::write_report`].
    ///
    /// Before any design is run, the model runs once at the inputs' medians (with
    /// gradients when GUDR will ask for them); if that run fails the study stops with the
    /// model's own error ([`UqError::Preflight`]).
    pub fn run(
        &self,
        model: &dyn Model,
        out_dir: &Path,
        threads: usize,
        exact: Option<Vec<RiskMeasures>>,
    ) -> Result<StudyResults, UqError> {
        self.validate()?;
        let correlated = self.correlated(model)?;
        let model: &dyn Model = correlated.as_ref().map_or(model, |c| c as &dyn Model);
        std::fs::create_dir_all(out_dir)
            .map_err(|e| UqError::io("create output folder", out_dir, e))?;
        let engine = Engine::with_results_file(model, &out_dir.join("runs.jsonl"), threads)?;
        self.run_on(&engine, exact)
    }

    /// `model` with the study's correlation (a Nataf copula over its inputs), or `None` when
    /// the inputs are independent.
    pub fn correlated<'m>(
        &self,
        model: &'m dyn Model,
    ) -> Result<Option<crate::model::CorrelatedModel<'m>>, UqError> {
        self.correlation
            .as_ref()
            .map(|c| crate::model::CorrelatedModel::new(model, c))
            .transpose()
    }

    /// Runs the study on `engine` (its model, results file and executor) and returns the
    /// results. Under [`Engine::dry_run`] it logs nothing and goes on past a ground truth
    /// without runs, so that every batch the study asks for is listed.
    pub fn run_on(
        &self,
        engine: &Engine,
        exact: Option<Vec<RiskMeasures>>,
    ) -> Result<StudyResults, UqError> {
        self.validate()?;
        let t0 = Instant::now();
        let model = engine.model();
        let dry = engine.is_dry_run();
        let qois = model.qoi_names().to_vec();
        let threshold_qoi: Vec<usize> = self
            .thresholds
            .iter()
            .map(|t| {
                qois.iter().position(|q| q == &t.qoi).ok_or_else(|| {
                    UqError::setting(
                        "thresholds.qoi",
                        &t.qoi,
                        &format!("not a QoI of the model ({})", qois.join(", ")),
                    )
                })
            })
            .collect::<Result<_, _>>()?;
        let inputs = model.inputs().to_vec();
        let d = inputs.len();
        let ps = self.percentile_samples;
        let log = |msg: String| {
            if !dry {
                eprintln!("[gust-uq {:>7.1} s] {msg}", t0.elapsed().as_secs_f64())
            }
        };

        // Preflight: one run at the medians (for uniform and normal inputs the centre run
        // of UDR and GUDR, so it is reused).
        let median: Vec<f64> = match model.copula() {
            Some(c) => c.from_standard_normal(&vec![0.0; d]),
            None => inputs.iter().map(|i| i.distribution.median()).collect(),
        };
        let want_gradient = self.gudr.is_some() && model.provides_gradients();
        // Under a dry run the preflight run is only listed, like every other run.
        if let Some(Err(reason)) = engine
            .evaluate("preflight", std::slice::from_ref(&median), want_gradient)?
            .pop()
            .filter(|_| !dry)
        {
            return Err(UqError::Preflight { x: median, reason });
        }
        log(format!("preflight run at the medians {median:?}: ok"));

        // Ground truth: direct scrambled-Sobol runs with intervals.
        let gt = &self.ground_truth;
        let mut truth_results = match crate::truth::sobol_truth(engine, gt, self.seed) {
            Err(_) if dry => TruthResults::without_runs(gt),
            r => r?,
        };
        log(format!(
            "ground truth: {} Sobol runs in {} scrambling(s) ({} failed)",
            gt.sobol_runs, gt.replicates, truth_results.sobol_failed
        ));
        // The truth's kriging uses the study's restarts when it sets them.
        let truth_starts = self
            .kriging
            .as_ref()
            .map_or(crate::kriging::DEFAULT_STARTS, |k| k.n_start);
        let kriging_truth = if gt.kriging_runs > 0 {
            let r = kriging(
                engine,
                &KrigingSettings {
                    runs: gt.kriging_runs,
                    design: DesignKind::LatinHypercube,
                    n_start: truth_starts,
                    percentile_samples: ps,
                    seed: derive_seed(self.seed, "truth-kriging"),
                },
            );
            let r = match r {
                Err(_) if dry => None,
                r => Some(r?),
            };
            log(format!("ground truth: kriging on {} runs", gt.kriging_runs));
            r.map(|r| r.risk)
        } else {
            None
        };
        let used = match gt.reference {
            TruthChoice::Exact if exact.is_none() => {
                return Err(UqError::setting(
                    "ground_truth.reference",
                    "exact",
                    "the model has no exact values",
                ))
            }
            TruthChoice::Kriging if kriging_truth.is_none() && !dry => {
                return Err(UqError::setting(
                    "ground_truth.reference",
                    "kriging",
                    "needs kriging_runs > 0",
                ))
            }
            c => c,
        };
        let truth: Vec<RiskMeasures> = match used {
            TruthChoice::Sobol => truth_results.sobol.clone(),
            TruthChoice::Kriging => kriging_truth.clone().unwrap_or_default(),
            TruthChoice::Exact => exact.clone().unwrap_or_default(),
        };
        // A dry run (the executor's planning pass) has no samples: no probability then.
        let truth_exceedance: Vec<Exceedance> = self
            .thresholds
            .iter()
            .zip(&threshold_qoi)
            .map(|(t, &q)| {
                let runs = truth_results.samples.get(q).map_or(&[][..], Vec::as_slice);
                crate::exceedance::from_runs(runs, t.value, gt.confidence)
            })
            .collect();

        let mut methods = Vec::new();
        let mut record = |method: &str,
                          budget: String,
                          t: Instant,
                          res: Result<Outcome, UqError>,
                          fallback_runs: usize| {
            let seconds = t.elapsed().as_secs_f64();
            let run = match res {
                Ok(o) => {
                    let relative_error = o
                        .risk
                        .iter()
                        .zip(&truth)
                        .map(|(r, t)| r.relative_errors(t))
                        .collect();
                    let exceedance = self
                        .thresholds
                        .iter()
                        .zip(&threshold_qoi)
                        .map(|(t, &q)| {
                            if o.direct {
                                crate::exceedance::from_runs(&o.samples[q], t.value, gt.confidence)
                            } else {
                                Exceedance {
                                    probability: crate::exceedance::fraction_above(
                                        &o.samples[q],
                                        t.value,
                                    ),
                                    interval: None,
                                }
                            }
                        })
                        .collect();
                    MethodRun {
                        method: method.into(),
                        budget,
                        runs: o.runs,
                        failed: o.failed,
                        seconds,
                        risk: o.risk,
                        relative_error,
                        error: None,
                        sobol: o.sobol,
                        exceedance,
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
                    sobol: None,
                    exceedance: vec![],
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
        let surrogate = |risk, runs, failed, samples| Outcome {
            risk,
            runs,
            failed,
            samples,
            direct: false,
            sobol: None,
        };
        if let Some(m) = &self.monte_carlo {
            for &n in &m.runs {
                let t = Instant::now();
                let r = monte_carlo(
                    engine,
                    &McSettings {
                        runs: n,
                        design: m.design,
                        confidence: gt.confidence,
                        bootstrap: 200,
                        seed: derive_seed(self.seed, "monte_carlo"),
                    },
                );
                let r = r.map(|r| Outcome {
                    direct: true,
                    ..surrogate(r.risk, r.runs, r.failed, r.samples)
                });
                record("monte_carlo", format!("N={n}"), t, r, n);
            }
        }
        let mut last_pce: Option<PolynomialChaos> = None;
        if let Some(m) = &self.nipc {
            for &p in &m.orders {
                let t = Instant::now();
                let runs =
                    ((m.oversampling * default_runs(d, p) as f64 / 2.0).ceil() as usize).max(1);
                let r = nipc(
                    engine,
                    &NipcSettings {
                        order: p,
                        runs: Some(runs),
                        design: m.design,
                        percentile_samples: ps,
                        seed: derive_seed(self.seed, "nipc"),
                    },
                );
                let r = r.map(|r| {
                    let sobol = (0..qois.len()).map(|q| pce_indices(&r.pce, q)).collect();
                    last_pce = Some(r.pce);
                    Outcome {
                        sobol: Some(sobol),
                        ..surrogate(r.risk, r.runs, r.failed, r.samples)
                    }
                });
                record("nipc", format!("p={p}"), t, r, runs);
            }
        }
        let mut last_kriging = Vec::new();
        if let Some(m) = &self.kriging {
            for &n in &m.runs {
                let t = Instant::now();
                let r = kriging(
                    engine,
                    &KrigingSettings {
                        runs: n,
                        design: m.design,
                        n_start: m.n_start,
                        percentile_samples: ps,
                        seed: derive_seed(self.seed, "kriging"),
                    },
                );
                let r = r.map(|r| {
                    last_kriging = r.predictors;
                    surrogate(r.risk, r.runs, r.failed, r.samples)
                });
                record("kriging", format!("N={n}"), t, r, n);
            }
        }
        for (name, m) in [("udr", &self.udr), ("gudr", &self.gudr)] {
            let Some(m) = m else { continue };
            for &n in &m.nodes {
                let t = Instant::now();
                let settings = UdrSettings {
                    nodes: n,
                    percentile_samples: ps,
                    seed: derive_seed(self.seed, "udr"),
                };
                let r = if name == "udr" {
                    udr(engine, &settings)
                } else {
                    gudr(engine, &settings)
                };
                let r = r.map(|r| surrogate(r.risk, r.runs, 0, r.samples));
                record(name, format!("n={n}"), t, r, d * n.saturating_sub(1) + 1);
            }
        }
        let saltelli = match &self.sensitivity {
            Some(c) => {
                let r = crate::sensitivity::saltelli(
                    engine,
                    &crate::sensitivity::SaltelliSettings {
                        base_runs: c.saltelli_runs,
                        bootstrap: c.bootstrap,
                        confidence: gt.confidence,
                        seed: derive_seed(self.seed, "saltelli"),
                    },
                );
                // A dry run lists the Saltelli runs; their analysis needs their values.
                let r = match r {
                    Err(_) if dry => None,
                    r => Some(r?),
                };
                if let Some(r) = &r {
                    for (q, name) in qois.iter().enumerate() {
                        let ix = &r.qois[q].indices;
                        log(format!(
                            "Sobol' indices of {name} (Saltelli, {} runs): S = {:.4?}, ST = {:.4?}",
                            r.runs, ix.first, ix.total
                        ));
                    }
                }
                r
            }
            None => None,
        };
        if let Some(pce) = &last_pce {
            for (q, name) in qois.iter().enumerate() {
                let ix = pce_indices(pce, q);
                log(format!(
                    "Sobol' indices of {name} (NIPC, last order): S = {:.4?}, ST = {:.4?}",
                    ix.first, ix.total
                ));
            }
        }
        let mut importance = Vec::new();
        for (k, (t, &q)) in self.thresholds.iter().zip(&threshold_qoi).enumerate() {
            log(format!(
                "P({} > {}) = {:.4e} [{:.4e}, {:.4e}] from the ground truth",
                t.qoi,
                t.value,
                truth_exceedance[k].probability,
                truth_exceedance[k].interval.map_or(f64::NAN, |i| i.0),
                truth_exceedance[k].interval.map_or(f64::NAN, |i| i.1)
            ));
            if t.importance_runs == 0 {
                continue;
            }
            // The design point is sought on the last NIPC expansion, else on kriging.
            let on_pce = |u: &[f64]| -> f64 {
                let pce = last_pce.as_ref().expect("checked");
                let x = match model.copula() {
                    Some(_) => u.to_vec(),
                    None => crate::exceedance::physical_point(model, u),
                };
                pce.evaluate(&x)[q]
            };
            let on_kriging = |u: &[f64]| -> f64 {
                last_kriging[q].predict(&crate::exceedance::physical_point(model, u))
            };
            let surrogate: &dyn Fn(&[f64]) -> f64 = if last_pce.is_some() {
                &on_pce
            } else if last_kriging.len() > q {
                &on_kriging
            } else {
                log(format!(
                    "importance sampling of {} > {} skipped: no NIPC or kriging surrogate",
                    t.qoi, t.value
                ));
                continue;
            };
            let r = crate::exceedance::importance_sampling(
                engine,
                surrogate,
                q,
                t.value,
                t.importance_runs,
                gt.confidence,
                derive_seed(self.seed, &format!("importance-{k}")),
            )?;
            log(format!(
                "P({} > {}) = {:.4e} (importance sampling, {} runs, β = {:.3}, c.o.v. {:.3})",
                t.qoi, t.value, r.exceedance.probability, r.runs, r.beta, r.cov
            ));
            importance.push(r);
        }
        let counts = engine.counts();
        log(format!(
            "done: {} runs executed now, {} resumed from file, {} failed",
            counts.executed, counts.resumed, counts.failed
        ));
        let mut results = StudyResults {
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
            discretisation: self.discretisation.clone(),
            counts,
            wall_seconds: t0.elapsed().as_secs_f64(),
            reproduction: None,
            thresholds: self.thresholds.clone(),
            truth_exceedance,
            importance,
            saltelli,
            correlation: self.correlation.clone(),
        };
        results.reproduction = self
            .reproduction
            .as_ref()
            .map(|spec| crate::reproduction::evaluate(&results, spec));
        Ok(results)
    }
}

/// Runs `study` over `model` with its runs executed by `executor`, recording to
/// `out/runs.jsonl` (resuming from it): the whole study's pending runs are listed first and
/// handed to the executor at once ([`Engine::run_plan`]), then the study is computed from
/// the recorded runs; runs it asks for beyond the list go to the executor as they come.
pub fn run_study(
    study: &Study,
    model: &dyn Model,
    out: &Path,
    exact: Option<Vec<RiskMeasures>>,
    executor: &dyn crate::engine::Executor,
) -> Result<StudyResults, UqError> {
    study.validate()?;
    std::fs::create_dir_all(out).map_err(|e| UqError::io("create output folder", out, e))?;
    let correlated = study.correlated(model)?;
    let model: &dyn Model = correlated.as_ref().map_or(model, |c| c as &dyn Model);
    let mut engine = Engine::with_results_file(model, &out.join("runs.jsonl"), 1)?;
    engine.set_executor(executor);
    let (_, plan) = engine.dry_run(|e| study.run_on(e, exact.clone()));
    engine.run_plan("study", &plan)?;
    study.run_on(&engine, exact)
}

#[cfg(test)]
mod tests {
    use super::*;

    /// One source for each case's study: the built-in studies are the case folders' study
    /// files as they are on disk now (not only as they were when the crate was built), and
    /// the co-simulation specs of the cases are those files' `[cosim]` tables.
    #[test]
    fn the_built_in_studies_are_the_case_files() {
        let read = |rel: &str| {
            let path = Path::new(env!("CARGO_MANIFEST_DIR")).join("..").join(rel);
            let text = std::fs::read_to_string(&path).unwrap();
            Study::from_toml(&text).unwrap()
        };
        let paper = read("examples/lpc_gust/paper/study.toml");
        let baseline = read("examples/lpc_gust/study.toml");
        assert_eq!(Study::default(), paper);
        assert_eq!(Study::paper(), paper);
        assert_eq!(Study::baseline(), baseline);
        assert_eq!(Some(crate::cosim::CosimSpec::paper()), paper.cosim);
        assert_eq!(Some(crate::cosim::CosimSpec::lpc_gust()), baseline.cosim);
        // The two cases differ where docs/paper-case.md says they do.
        assert_ne!(paper.cosim, baseline.cosim);
        assert_eq!(paper.ground_truth.sobol_runs, 32768);
    }

    #[test]
    fn default_study_round_trips_through_toml() {
        let s = Study::default();
        let text = s.to_toml();
        let back = Study::from_toml(&text).unwrap();
        assert_eq!(back, s);
        assert!(Study::from_toml("seed = 1\ninputs = []\nqois = []\nbogus = 3").is_err());
    }

    /// The executor's planning pass (a dry run, no samples) of a study with thresholds lists
    /// its batches: the truth's exceedance is not counted from runs it does not have (it
    /// indexed an empty sample list, which `bench_slurm` found on the paper study).
    #[test]
    fn a_dry_run_with_thresholds_plans_its_batches() {
        let text = "seed = 1\ninputs = []\nqois = []\npercentile_samples = 1000\n[ground_truth]\nsobol_runs = 64\nreplicates = 1\nkriging_runs = 0\n[monte_carlo]\nruns = [16]\n[[thresholds]]\nqoi = \"sum\"\nvalue = 2.5\nimportance_runs = 0\n";
        let study = Study::from_toml(text).unwrap();
        let model = crate::analytic::AnalyticModel::from_spec("sum").unwrap();
        let engine = Engine::in_memory(&model, 1).unwrap();
        let (_, plan) = engine.dry_run(|e| study.run_on(e, None));
        let runs: usize = plan.iter().map(|b| b.points.len()).sum();
        assert!(runs >= 64 + 16, "{runs} planned runs");
    }
}

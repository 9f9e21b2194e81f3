//! The report's Sobol'-index and exceedance tables (Markdown), shared by `report.md` and
//! the command line's summary.

use crate::results::{MethodRun, StudyResults};
use crate::sensitivity::SobolIndices;
use std::fmt::Write as _;

fn f4(v: f64) -> String {
    if v.is_finite() {
        format!("{v:.4}")
    } else {
        "—".into()
    }
}

/// The Sobol' indices of the last successful NIPC order, with its budget.
pub fn last_pce_indices(r: &StudyResults) -> Option<(&MethodRun, &Vec<SobolIndices>)> {
    r.methods
        .iter()
        .rev()
        .find(|m| m.method == "nipc" && m.error.is_none())
        .and_then(|m| m.sobol.as_ref().map(|s| (m, s)))
}

/// "## Sensitivity": first-order and total indices of every QoI, from the last NIPC
/// expansion and from the Saltelli scheme (with bootstrap intervals). Empty when the
/// study has neither.
pub fn sensitivity_section(r: &StudyResults) -> String {
    let pce = last_pce_indices(r);
    if pce.is_none() && r.saltelli.is_none() {
        return String::new();
    }
    let mut s = String::new();
    let _ = writeln!(s, "\n## Sensitivity: Sobol' indices\n\nFirst-order S_i = V[E(y | x_i)]/V(y) (the share of the variance input i explains alone) and total ST_i = E[V(y | x_~i)]/V(y) (its share including every interaction). From the coefficients of the highest-order NIPC expansion (no extra run), and from the Saltelli scheme with the Jansen estimators (separate runs){}.\n",
        r.saltelli.as_ref().map(|m| format!(", N = {} base rows, {} runs, {}-level bootstrap intervals", m.base_runs, m.runs, m.confidence)).unwrap_or_default());
    let mut header = String::from("| QoI | source | index |");
    let mut rule = String::from("|---|---|---|");
    for i in &r.inputs {
        header.push_str(&format!(" {} |", i.name));
        rule.push_str("---|");
    }
    let _ = writeln!(s, "{header}\n{rule}");
    for (q, name) in r.qois.iter().enumerate() {
        if let Some((m, ix)) = pce {
            let src = format!("NIPC {}", m.budget);
            for (label, v) in [("S", &ix[q].first), ("ST", &ix[q].total)] {
                let cells: Vec<String> = v.iter().map(|&x| f4(x)).collect();
                let _ = writeln!(s, "| {name} | {src} | {label} | {} |", cells.join(" | "));
            }
        }
        if let Some(sal) = r.saltelli.as_ref().and_then(|m| m.qois.get(q)) {
            let src = "Saltelli";
            for (label, v, ci) in [
                ("S", &sal.indices.first, &sal.first_interval),
                ("ST", &sal.indices.total, &sal.total_interval),
            ] {
                let cells: Vec<String> = v
                    .iter()
                    .zip(ci)
                    .map(|(&x, (lo, hi))| format!("{} [{}, {}]", f4(x), f4(*lo), f4(*hi)))
                    .collect();
                let _ = writeln!(s, "| {name} | {src} | {label} | {} |", cells.join(" | "));
            }
        }
    }
    s
}

fn probability(p: f64, interval: Option<(f64, f64)>) -> String {
    match interval {
        Some((lo, hi)) => format!("{p:.3e} [{lo:.2e}, {hi:.2e}]"),
        None => format!("{p:.3e}"),
    }
}

/// "## Exceedance probabilities": P(QoI > value) for every threshold of the study, from
/// the ground truth (Wilson interval), importance sampling, and every method at its
/// largest successful budget (results.json has every budget). Empty without thresholds.
pub fn exceedance_section(r: &StudyResults) -> String {
    if r.thresholds.is_empty() {
        return String::new();
    }
    let mut s = String::new();
    let _ = writeln!(s, "\n## Exceedance probabilities\n\nP(QoI > value) for the study's thresholds. Direct runs (ground truth, Monte Carlo) with the Wilson score interval at the truth's confidence {}; surrogates by the fraction of their sampled values above the value; importance sampling around the design point of a surrogate, with its normal interval. Methods at their largest budget.\n",
        r.truth.confidence);
    let mut header = String::from("| source | runs |");
    let mut rule = String::from("|---|---|");
    for t in &r.thresholds {
        header.push_str(&format!(" P({} > {}) |", t.qoi, t.value));
        rule.push_str("---|");
    }
    let _ = writeln!(s, "{header}\n{rule}");
    let truth: Vec<String> = r
        .truth_exceedance
        .iter()
        .map(|e| probability(e.probability, e.interval))
        .collect();
    let _ = writeln!(
        s,
        "| ground truth (Sobol') | {} | {} |",
        r.truth.sobol_runs,
        truth.join(" | ")
    );
    let cells: Vec<String> = r
        .thresholds
        .iter()
        .map(|t| {
            r.importance
                .iter()
                .find(|i| i.qoi == t.qoi && i.value == t.value)
                .map(|i| {
                    format!(
                        "{} ({} runs, β = {:.2})",
                        probability(i.exceedance.probability, i.exceedance.interval),
                        i.runs,
                        i.beta
                    )
                })
                .unwrap_or_else(|| "—".into())
        })
        .collect();
    if !r.importance.is_empty() {
        let _ = writeln!(s, "| importance sampling | | {} |", cells.join(" | "));
    }
    // Each method once, at its largest successful budget, in the study's order.
    let mut last: Vec<&MethodRun> = Vec::new();
    for m in &r.methods {
        if m.error.is_some() || m.exceedance.is_empty() {
            continue;
        }
        match last.iter_mut().find(|l| l.method == m.method) {
            Some(l) => *l = m,
            None => last.push(m),
        }
    }
    for m in last {
        let cells: Vec<String> = m
            .exceedance
            .iter()
            .map(|e| probability(e.probability, e.interval))
            .collect();
        let _ = writeln!(
            s,
            "| {} {} | {} | {} |",
            m.method,
            m.budget,
            m.runs,
            cells.join(" | ")
        );
    }
    s
}

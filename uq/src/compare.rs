//! Side-by-side comparison of studies of the same inputs and QoIs (for example the shell and
//! the box-beam structural unit): the ground truths' risk measures, with their confidence
//! intervals, the ratio to the first study, and the paper's values.

use crate::error::UqError;
use crate::results::StudyResults;
use std::fmt::Write;
use std::path::Path;

/// Reads `DIR/results.json` of a finished study.
pub fn load_results(dir: &Path) -> Result<StudyResults, UqError> {
    let path = dir.join("results.json");
    let text = std::fs::read_to_string(&path)
        .map_err(|e| UqError::io("read (run the study first)", &path, e))?;
    serde_json::from_str(&text).map_err(|e| UqError::Json {
        what: format!("{} (not a study's results)", path.display()),
        reason: e.to_string(),
    })
}

/// The comparison as Markdown. `studies` are (label, results); all must share the QoIs.
pub fn compare_markdown(studies: &[(String, StudyResults)]) -> Result<String, UqError> {
    let Some((_, first)) = studies.first() else {
        return Err(UqError::setting("studies", 0, "nothing to compare"));
    };
    if let Some((label, r)) = studies.iter().find(|(_, r)| r.qois != first.qois) {
        return Err(UqError::setting(
            "studies",
            label,
            &format!("has QoIs {:?}, the first has {:?}", r.qois, first.qois),
        ));
    }
    let mut md = String::new();
    let _ = writeln!(md, "# Comparison of {} studies\n", studies.len());
    for (label, r) in studies {
        let _ = writeln!(
            md,
            "- **{label}**: {} ({} direct Sobol runs, {:.0} s)",
            r.title, r.truth.sobol_runs, r.wall_seconds
        );
    }
    for (q, name) in first.qois.iter().enumerate() {
        let _ = writeln!(md, "\n## {name}\n");
        let _ = writeln!(
            md,
            "| study | mean | std | 95th percentile | mean / first | std / first | p95 / first |"
        );
        let _ = writeln!(md, "|---|---|---|---|---|---|---|");
        let base = &first.truth.sobol[q];
        for (label, r) in studies {
            let t = &r.truth.sobol[q];
            let iv = r.truth.sobol_intervals.get(q);
            let ci = |x: f64, lo_hi: Option<(f64, f64)>| match lo_hi {
                Some((lo, hi)) => format!("{x:.5} [{lo:.5}, {hi:.5}]"),
                None => format!("{x:.5}"),
            };
            let _ = writeln!(
                md,
                "| {label} | {} | {} | {} | {:.4} | {:.4} | {:.4} |",
                ci(t.mean, iv.map(|i| i.mean)),
                ci(t.std, iv.map(|i| i.std)),
                ci(t.p95, iv.map(|i| i.p95)),
                t.mean / base.mean,
                t.std / base.std,
                t.p95 / base.p95
            );
        }
        if let Some(p) = first.paper_reference.iter().find(|p| &p.qoi == name) {
            let _ = writeln!(
                md,
                "| paper (its own model) | {} | {} | {} | {:.4} | {:.4} | {:.4} |",
                p.mean,
                p.std,
                p.p95,
                p.mean / base.mean,
                p.std / base.std,
                p.p95 / base.p95
            );
        }
    }
    let _ = writeln!(
        md,
        "\nIntervals: {:.0} % confidence of the direct Sobol runs.",
        100.0 * first.truth.confidence
    );
    Ok(md)
}

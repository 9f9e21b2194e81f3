//! Figures of a study (plotters, PNG and SVG): the probability densities of the QoIs
//! (Gaussian kernel density estimate of the direct runs, Silverman's rule bandwidth;
//! Silverman 1986, eq. 3.31) and, per QoI, the convergence figure: relative error of
//! mean, std and 95th percentile against the number of model runs, log-log, one line
//! per method, over a shaded band up to the ground truth's relative half-width, where an
//! error cannot be told from zero with that truth (the report's "< truth"); and per QoI the bar chart of its Sobol' indices (first-order and total,
//! from the NIPC expansion and the Saltelli scheme).

use crate::error::UqError;
use crate::results::StudyResults;
use crate::stats::{percentile, std_dev};
use plotters::coord::Shift;
use plotters::prelude::*;
use std::path::{Path, PathBuf};

/// The colour of the band an error cannot be resolved in (below the truth's half-width).
const UNRESOLVED: RGBColor = RGBColor(255, 190, 60);

/// The legend of that band.
const UNRESOLVED_LABEL: &str = "< truth: below the truth's resolution";

const METHODS: [(&str, &str, RGBColor); 5] = [
    ("monte_carlo", "Monte Carlo", RGBColor(110, 110, 110)),
    ("nipc", "NIPC", RGBColor(31, 119, 180)),
    ("kriging", "Kriging", RGBColor(214, 39, 40)),
    ("udr", "UDR", RGBColor(44, 160, 44)),
    ("gudr", "GUDR", RGBColor(148, 103, 189)),
];

fn plot_err(path: &Path, e: impl std::fmt::Display) -> UqError {
    UqError::Plot {
        path: path.to_path_buf(),
        reason: e.to_string(),
    }
}

/// Gaussian KDE of `x` at `grid` (density in 1/unit of x).
pub fn kde(x: &[f64], grid: &[f64]) -> Vec<f64> {
    let n = x.len() as f64;
    let iqr = percentile(x, 75.0) - percentile(x, 25.0);
    let s = std_dev(x).min(iqr / 1.34).max(f64::MIN_POSITIVE);
    let h = 0.9 * s * n.powf(-0.2);
    let c = 1.0 / (n * h * (2.0 * std::f64::consts::PI).sqrt());
    grid.iter()
        .map(|g| {
            c * x
                .iter()
                .map(|xi| (-0.5 * ((g - xi) / h).powi(2)).exp())
                .sum::<f64>()
        })
        .collect()
}

fn draw_density<DB: DrawingBackend>(
    area: &DrawingArea<DB, Shift>,
    name: &str,
    x: &[f64],
) -> Result<(), String> {
    let lo = x.iter().cloned().fold(f64::INFINITY, f64::min);
    let hi = x.iter().cloned().fold(f64::NEG_INFINITY, f64::max);
    if hi <= lo || !lo.is_finite() || !hi.is_finite() {
        // A constant (or non-finite) sample has no density to draw.
        area.titled(
            &format!("{name}: constant sample, no density"),
            ("sans-serif", 16),
        )
        .map_err(|e| e.to_string())?;
        return Ok(());
    }
    let pad = 0.1 * (hi - lo);
    let grid: Vec<f64> = (0..200)
        .map(|i| lo - pad + (hi - lo + 2.0 * pad) * i as f64 / 199.0)
        .collect();
    let dens = kde(x, &grid);
    let top = dens.iter().cloned().fold(0.0, f64::max) * 1.1;
    let mut chart = ChartBuilder::on(area)
        .caption(format!("density of {name}"), ("sans-serif", 20))
        .margin(10)
        .x_label_area_size(40)
        .y_label_area_size(60)
        .build_cartesian_2d((lo - pad)..(hi + pad), 0.0..top.max(1e-300))
        .map_err(|e| e.to_string())?;
    chart
        .configure_mesh()
        .x_desc(name)
        .y_desc("probability density")
        .draw()
        .map_err(|e| e.to_string())?;
    chart
        .draw_series(LineSeries::new(
            grid.iter().cloned().zip(dens.iter().cloned()),
            BLUE.stroke_width(2),
        ))
        .map_err(|e| e.to_string())?;
    let p95 = percentile(x, 95.0);
    chart
        .draw_series(LineSeries::new(
            vec![(p95, 0.0), (p95, top)],
            RED.stroke_width(1),
        ))
        .map_err(|e| e.to_string())?
        .label("95th percentile")
        .legend(|(x, y)| PathElement::new(vec![(x, y), (x + 20, y)], RED));
    chart
        .configure_series_labels()
        .border_style(BLACK)
        .background_style(WHITE.mix(0.8))
        .draw()
        .map_err(|e| e.to_string())?;
    Ok(())
}

fn draw_convergence<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    r: &StudyResults,
    q: usize,
) -> Result<(), String> {
    root.fill(&WHITE).map_err(|e| e.to_string())?;
    let (title, body) = root.split_vertically(40);
    title
        .titled(
            &format!("convergence of {} (truth: {:?})", r.qois[q], r.truth.used),
            ("sans-serif", 22),
        )
        .map_err(|e| e.to_string())?;
    let panels = body.split_evenly((1, 3));
    let floor = 1e-16;
    let resolution = r.truth.relative_half_widths(q);
    for (k, (panel, label)) in panels
        .iter()
        .zip(["mean", "standard deviation", "95th percentile"])
        .enumerate()
    {
        let pts = |m: &str| -> Vec<(f64, f64)> {
            r.methods
                .iter()
                .filter(|run| {
                    run.method == m && run.error.is_none() && run.relative_error.len() > q
                })
                .map(|run| {
                    (
                        run.runs as f64,
                        run.relative_error[q].as_array()[k].max(floor),
                    )
                })
                .filter(|p| p.1.is_finite())
                .collect()
        };
        let all: Vec<(f64, f64)> = METHODS.iter().flat_map(|(m, _, _)| pts(m)).collect();
        if all.is_empty() {
            continue;
        }
        // The truth's relative half-width: errors below it are not measured (docs/design.md
        // section 8, "< truth" in the report), so the axis shows it and the band is shaded.
        let band = Some(resolution[k]).filter(|h| h.is_finite() && *h > floor);
        let xmin = all.iter().map(|p| p.0).fold(f64::INFINITY, f64::min) / 1.3;
        let xmax = all.iter().map(|p| p.0).fold(0.0, f64::max) * 1.3;
        let mut ymin = all.iter().map(|p| p.1).fold(f64::INFINITY, f64::min) / 3.0;
        let mut ymax = all.iter().map(|p| p.1).fold(0.0, f64::max) * 3.0;
        if let Some(h) = band {
            ymin = ymin.min(h / 3.0);
            ymax = ymax.max(h * 3.0);
        }
        let mut chart = ChartBuilder::on(panel)
            .caption(label, ("sans-serif", 18))
            .margin(8)
            .x_label_area_size(40)
            .y_label_area_size(60)
            .build_cartesian_2d((xmin..xmax).log_scale(), (ymin..ymax).log_scale())
            .map_err(|e| e.to_string())?;
        chart
            .configure_mesh()
            .x_labels(6)
            .y_labels(6)
            .max_light_lines(1)
            .x_label_formatter(&|v| format!("{v:.0}"))
            .x_desc("number of model runs")
            .y_desc("relative error")
            .y_label_formatter(&|v| format!("{v:.0e}"))
            .draw()
            .map_err(|e| e.to_string())?;
        if let Some(h) = band {
            chart
                .draw_series(std::iter::once(Rectangle::new(
                    [(xmin, ymin), (xmax, h)],
                    UNRESOLVED.mix(0.35).filled(),
                )))
                .map_err(|e| e.to_string())?
                .label(UNRESOLVED_LABEL)
                .legend(|(x, y)| {
                    Rectangle::new([(x, y - 5), (x + 20, y + 5)], UNRESOLVED.mix(0.35).filled())
                });
        }
        for (m, name, color) in METHODS {
            let p = pts(m);
            if p.is_empty() {
                continue;
            }
            chart
                .draw_series(LineSeries::new(p.clone(), color.stroke_width(2)))
                .map_err(|e| e.to_string())?
                .label(name)
                .legend(move |(x, y)| {
                    PathElement::new(vec![(x, y), (x + 20, y)], color.stroke_width(2))
                });
            chart
                .draw_series(p.iter().map(|&c| Circle::new(c, 3, color.filled())))
                .map_err(|e| e.to_string())?;
        }
        chart
            .configure_series_labels()
            .position(SeriesLabelPosition::LowerLeft)
            .border_style(BLACK)
            .background_style(WHITE.mix(0.8))
            .draw()
            .map_err(|e| e.to_string())?;
    }
    root.present().map_err(|e| e.to_string())?;
    Ok(())
}

fn draw_densities<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    r: &StudyResults,
) -> Result<(), String> {
    root.fill(&WHITE).map_err(|e| e.to_string())?;
    let areas = root.split_evenly((1, r.qois.len().max(1)));
    for (q, a) in areas.iter().enumerate() {
        if r.truth.samples.get(q).map(|s| s.len() > 1).unwrap_or(false) {
            draw_density(a, &r.qois[q], &r.truth.samples[q])?;
        }
    }
    root.present().map_err(|e| e.to_string())
}

/// The index series of QoI `q`: (label, colour, one value per input).
fn index_series(r: &StudyResults, q: usize) -> Vec<(String, RGBColor, Vec<f64>)> {
    let mut out = Vec::new();
    if let Some((m, ix)) = crate::report_tables::last_pce_indices(r) {
        out.push((
            format!("S, NIPC {}", m.budget),
            RGBColor(158, 202, 225),
            ix[q].first.clone(),
        ));
        out.push((
            format!("ST, NIPC {}", m.budget),
            RGBColor(31, 119, 180),
            ix[q].total.clone(),
        ));
    }
    if let Some(sal) = r.saltelli.as_ref().and_then(|s| s.qois.get(q)) {
        out.push((
            "S, Saltelli".into(),
            RGBColor(253, 174, 107),
            sal.indices.first.clone(),
        ));
        out.push((
            "ST, Saltelli".into(),
            RGBColor(230, 85, 13),
            sal.indices.total.clone(),
        ));
    }
    out
}

fn draw_indices<DB: DrawingBackend>(
    root: &DrawingArea<DB, Shift>,
    r: &StudyResults,
    q: usize,
) -> Result<(), String> {
    root.fill(&WHITE).map_err(|e| e.to_string())?;
    let series = index_series(r, q);
    let (d, k) = (r.inputs.len() as i32, series.len() as i32 + 1);
    let names: Vec<String> = r.inputs.iter().map(|i| i.name.clone()).collect();
    let mut chart = ChartBuilder::on(root)
        .caption(
            format!("Sobol' indices of {}", r.qois[q]),
            ("sans-serif", 18),
        )
        .margin(8)
        .x_label_area_size(40)
        .y_label_area_size(50)
        .build_cartesian_2d((0..d * k).into_segmented(), 0.0..1.05)
        .map_err(|e| e.to_string())?;
    chart
        .configure_mesh()
        .disable_x_mesh()
        .x_labels((d * k) as usize)
        .x_label_formatter(&|v| match v {
            SegmentValue::CenterOf(c) if c % k == (k - 1) / 2 => {
                names.get((c / k) as usize).cloned().unwrap_or_default()
            }
            _ => String::new(),
        })
        .y_desc("index")
        .draw()
        .map_err(|e| e.to_string())?;
    for (j, (label, color, values)) in series.into_iter().enumerate() {
        let data: Vec<(i32, f64)> = (0..d)
            .map(|i| (i * k + j as i32, values[i as usize].clamp(0.0, 1.05)))
            .collect();
        chart
            .draw_series(
                Histogram::vertical(&chart)
                    .style(color.filled())
                    .margin(1)
                    .data(data),
            )
            .map_err(|e| e.to_string())?
            .label(label)
            .legend(move |(x, y)| Rectangle::new([(x, y - 5), (x + 12, y + 5)], color.filled()));
    }
    chart
        .configure_series_labels()
        .position(SeriesLabelPosition::UpperRight)
        .border_style(BLACK)
        .background_style(WHITE.mix(0.8))
        .draw()
        .map_err(|e| e.to_string())?;
    root.present().map_err(|e| e.to_string())
}

/// Writes `densities.{png,svg}`, `convergence_<qoi>.{png,svg}` and, when the study has
/// Sobol' indices, `sobol_<qoi>.{png,svg}` into `dir`; returns the files written.
pub fn write_figures(r: &StudyResults, dir: &Path) -> Result<Vec<PathBuf>, UqError> {
    std::fs::create_dir_all(dir).map_err(|e| UqError::io("create figure folder", dir, e))?;
    let mut files = Vec::new();
    let nq = r.qois.len();
    // Draws one figure with `$draw(area, args..)` on the backend of `$ext`, into `$path`.
    macro_rules! figure {
        ($ext:expr, $path:expr, $size:expr, $draw:ident($($arg:expr),*)) => {{
            let path = $path;
            let drawn = if $ext == "png" {
                $draw(&BitMapBackend::new(&path, $size).into_drawing_area(), $($arg),*)
            } else {
                $draw(&SVGBackend::new(&path, $size).into_drawing_area(), $($arg),*)
            };
            drawn.map_err(|e| plot_err(&path, e))?;
            files.push(path);
        }};
    }
    for ext in ["png", "svg"] {
        let size = (520 * nq.max(1) as u32, 420);
        figure!(
            ext,
            dir.join(format!("densities.{ext}")),
            size,
            draw_densities(r)
        );
        for q in 0..nq {
            let path = dir.join(format!("convergence_{}.{ext}", r.qois[q]));
            figure!(ext, path, (1500, 480), draw_convergence(r, q));
            if !index_series(r, q).is_empty() {
                let path = dir.join(format!("sobol_{}.{ext}", r.qois[q]));
                figure!(ext, path, (640, 420), draw_indices(r, q));
            }
        }
    }
    Ok(files)
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::analytic::AnalyticModel;
    use crate::study::Study;

    /// A small study of the sum of three uniforms: a truth of 256 runs in 8 scramblings
    /// percent wide) and Monte Carlo and NIPC, whose NIPC errors lie far below it.
    fn small_study() -> StudyResults {
        let text = r#"
seed = 3
inputs = []
qois = []
percentile_samples = 2000
[ground_truth]
sobol_runs = 256
replicates = 8
kriging_runs = 0
[monte_carlo]
runs = [16, 64]
design = "sobol"
[nipc]
orders = [1, 2]
"#;
        let study = Study::from_toml(text).unwrap();
        let model = AnalyticModel::from_spec("sum").unwrap();
        let dir = tempfile::tempdir().unwrap();
        study.run(&model, dir.path(), 1, None).unwrap()
    }

    #[test]
    fn the_convergence_figure_shades_what_the_truth_cannot_resolve() {
        let r = small_study();
        let mut svg = String::new();
        {
            let root = SVGBackend::with_string(&mut svg, (1500, 480)).into_drawing_area();
            draw_convergence(&root, &r, 0).unwrap();
        }
        let band = format!(
            "fill=\"#{:02X}{:02X}{:02X}\"",
            UNRESOLVED.0, UNRESOLVED.1, UNRESOLVED.2
        );
        // One band per panel (mean, std, p95) and one legend swatch per panel.
        assert_eq!(
            svg.matches(&band).count(),
            6,
            "{}",
            &svg[..svg.len().min(2000)]
        );
        // Its legend in each panel (the SVG escapes the `<`).
        assert_eq!(svg.matches("&lt; truth: below the truth").count(), 3);
        // The truth's resolution is the report's: every half-width is positive and finite.
        let h = r.truth.relative_half_widths(0);
        assert!(h.iter().all(|h| h.is_finite() && *h > 0.0), "{h:?}");
    }
}

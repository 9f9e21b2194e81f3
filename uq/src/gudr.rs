//! Gradient-enhanced univariate dimension reduction (Wang et al. 2024; docs/design.md
//! section 8): y_G(x) = ŷ_UDR(x) + ½ Σᵢ Σ_{j≠i} [∂ⱼy(μ + Δᵢeᵢ) − ∂ⱼy(μ)] Δⱼ, Δ = x − μ,
//! using gradients at the same univariate nodes as UDR. Exact for any function whose
//! mixed terms are bilinear; its mean equals UDR's (the correction has zero mean for
//! independent inputs). Moments and percentile come from the tensor polynomial-chaos
//! surrogate of y_G on the n^d grid of the univariate data.

use crate::engine::Engine;
use crate::error::UqError;
use crate::stats::RiskMeasures;
use crate::udr::{
    surrogate_p95, tensor_surrogate, udr_grid_value, univariate_runs, UdrResult, UdrSettings,
    UnivariateData,
};

/// GUDR value on the tensor grid node k.
pub fn gudr_grid_value(data: &UnivariateData, k: &[usize]) -> Vec<f64> {
    let d = data.center.len();
    let mut y = udr_grid_value(data, k);
    let (Some(gc), Some(g)) = (&data.grad_center, &data.grads) else {
        return y;
    };
    let delta: Vec<f64> = (0..d)
        .map(|j| data.nodes[j][k[j]] - data.center[j])
        .collect();
    for (q, yq) in y.iter_mut().enumerate() {
        let mut corr = 0.0;
        for i in 0..d {
            for j in 0..d {
                if j != i {
                    corr += (g[i][k[i]][q][j] - gc[q][j]) * delta[j];
                }
            }
        }
        *yq += 0.5 * corr;
    }
    y
}

/// One GUDR estimate; the model must provide gradients.
pub fn gudr(engine: &Engine, s: &UdrSettings) -> Result<UdrResult, UqError> {
    if !engine.model().provides_gradients() {
        return Err(UqError::Model(crate::error::ModelError::NoGradients {
            model: engine.model().qoi_names().join(","),
        }));
    }
    let data = univariate_runs(engine, s.nodes, true, "GUDR")?;
    let nq = data.y_center.len();
    let pce = tensor_surrogate(&data, &|k| gudr_grid_value(&data, k), nq)?;
    let p95 = surrogate_p95(&pce, s.percentile_samples, s.seed)?;
    let risk = (0..nq)
        .map(|q| RiskMeasures {
            mean: pce.mean(q),
            std: pce.variance(q).sqrt(),
            p95: p95[q],
        })
        .collect();
    Ok(UdrResult {
        risk,
        runs: data.runs,
    })
}

//! Univariate dimension reduction (Rahman & Xu 2004, Prob. Eng. Mech. 19, eq. 5–13):
//! y(x) ≈ ŷ(x) = Σᵢ y(μ₁,…,xᵢ,…,μ_d) − (d − 1) y(μ), each univariate function sampled on
//! the n-point Gauss rule of its input (cost d(n − 1) + 1 runs for odd n, whose middle
//! node is the mean). Mean = Σᵢ mᵢ − (d − 1) y(μ), variance = Σᵢ Vᵢ with mᵢ, Vᵢ the
//! Gauss-rule mean and variance of the i-th univariate function. The percentile comes
//! from a tensor polynomial-chaos surrogate of ŷ built on the n^d grid of the univariate
//! data (no new runs), sampled.

use crate::design::{map_to_inputs, unit_design, DesignKind};
use crate::dist::Distribution;
use crate::engine::Engine;
use crate::error::UqError;
use crate::poly::{tensor_indices, PolynomialChaos};
use crate::quadrature::gauss_rule_for;
use crate::stats::{percentile, RiskMeasures};
use rayon::prelude::*;
use serde::{Deserialize, Serialize};

/// Largest tensor grid the percentile surrogate accepts.
pub const MAX_TENSOR_POINTS: usize = 200_000;

/// Settings of a UDR or GUDR estimate.
#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct UdrSettings {
    /// Gauss points per input (odd n shares the centre run).
    pub nodes: usize,
    /// Points at which the surrogate is sampled for the percentile.
    pub percentile_samples: usize,
    /// Seed of the percentile sample.
    pub seed: u64,
}

/// Result of a UDR or GUDR estimate.
#[derive(Clone, Debug, Serialize, Deserialize)]
pub struct UdrResult {
    /// Risk measures per QoI.
    pub risk: Vec<RiskMeasures>,
    /// Distinct model runs used.
    pub runs: usize,
}

/// Model data along the univariate lines through the mean.
pub struct UnivariateData {
    /// Distribution of each input, in the model's input order.
    pub distributions: Vec<Distribution>,
    /// Mean point μ.
    pub center: Vec<f64>,
    /// Gauss nodes `[input][k]` in input units.
    pub nodes: Vec<Vec<f64>>,
    /// Gauss weights `[input][k]` (sum 1).
    pub weights: Vec<Vec<f64>>,
    /// y(μ) per QoI.
    pub y_center: Vec<f64>,
    /// y(μ + (x_ik − μᵢ) eᵢ) `[input][k][qoi]`.
    pub y: Vec<Vec<Vec<f64>>>,
    /// ∇y(μ) `[qoi][input]`, when gradients were asked.
    pub grad_center: Option<Vec<Vec<f64>>>,
    /// ∇y at the univariate nodes `[input][k][qoi][input]`, when asked.
    pub grads: Option<Vec<Vec<Vec<Vec<f64>>>>>,
    /// Distinct model runs: d(n − 1) + 1 for odd n (the centre is a node), d·n + 1 for even n.
    pub runs: usize,
}

/// Runs the model at the centre and along each univariate Gauss line.
pub fn univariate_runs(
    engine: &Engine,
    n: usize,
    want_gradient: bool,
    method: &str,
) -> Result<UnivariateData, UqError> {
    if n < 1 {
        return Err(UqError::setting(
            &format!("{method}.nodes"),
            n,
            "must be ≥ 1",
        ));
    }
    let inputs = engine.model().inputs();
    let d = inputs.len();
    let distributions: Vec<Distribution> = inputs.iter().map(|i| i.distribution.clone()).collect();
    let center: Vec<f64> = distributions.iter().map(|d| d.mean()).collect();
    let mut nodes = Vec::new();
    let mut weights = Vec::new();
    for dist in &distributions {
        let (x, w) = gauss_rule_for(dist, n)?;
        nodes.push(x);
        weights.push(w);
    }
    let mut pts = vec![center.clone()];
    for i in 0..d {
        for &x in &nodes[i] {
            let mut p = center.clone();
            p[i] = x;
            pts.push(p);
        }
    }
    let out = engine.evaluate(&format!("{method} n={n}"), &pts, want_gradient)?;
    let mut evals = Vec::with_capacity(out.len());
    for (p, o) in pts.iter().zip(out) {
        match o {
            Ok(e) => evals.push(e),
            Err(reason) => {
                return Err(UqError::RequiredRunFailed {
                    method: method.into(),
                    x: p.clone(),
                    reason,
                })
            }
        }
    }
    let runs = {
        let mut keys: Vec<String> = pts
            .iter()
            .map(|p| crate::engine::run_key(p, want_gradient))
            .collect();
        keys.sort();
        keys.dedup();
        keys.len()
    };
    let y_center = evals[0].values.clone();
    let y = (0..d)
        .map(|i| {
            (0..n)
                .map(|k| evals[1 + i * n + k].values.clone())
                .collect()
        })
        .collect();
    let (grad_center, grads) = if want_gradient {
        let g = |e: &crate::model::Evaluation| e.gradients.clone().unwrap_or_default();
        (
            Some(g(&evals[0])),
            Some(
                (0..d)
                    .map(|i| (0..n).map(|k| g(&evals[1 + i * n + k])).collect())
                    .collect(),
            ),
        )
    } else {
        (None, None)
    };
    Ok(UnivariateData {
        distributions,
        center,
        nodes,
        weights,
        y_center,
        y,
        grad_center,
        grads,
        runs,
    })
}

/// Projects grid values onto the tensor orthonormal basis of degree ≤ n − 1 per input by
/// tensor Gauss quadrature: c_α = Σ_k W_k y_k Ψ_α(x_k) (exact for the UDR and GUDR
/// functions, whose univariate parts have degree ≤ n − 1 through n nodes).
pub fn tensor_surrogate(
    data: &UnivariateData,
    grid_values: &(dyn Fn(&[usize]) -> Vec<f64> + Sync),
    nq: usize,
) -> Result<PolynomialChaos, UqError> {
    let d = data.center.len();
    let n = data.nodes[0].len();
    let total = n
        .checked_pow(d as u32)
        .filter(|&t| t <= MAX_TENSOR_POINTS)
        .ok_or_else(|| {
            UqError::setting(
                "nodes",
                n,
                &format!("tensor grid n^d with d = {d} exceeds {MAX_TENSOR_POINTS} points"),
            )
        })?;
    let indices = tensor_indices(d, n - 1);
    let grid: Vec<Vec<usize>> = (0..total)
        .map(|mut t| {
            (0..d)
                .map(|_| {
                    let k = t % n;
                    t /= n;
                    k
                })
                .collect::<Vec<usize>>()
                .into_iter()
                .rev()
                .collect()
        })
        .collect();
    let contributions: Vec<Vec<Vec<f64>>> = grid
        .par_iter()
        .map(|k| {
            let x: Vec<f64> = (0..d).map(|i| data.nodes[i][k[i]]).collect();
            let w: f64 = (0..d).map(|i| data.weights[i][k[i]]).product();
            let psi = PolynomialChaos::basis(&data.distributions, &indices, &x);
            let y = grid_values(k);
            (0..nq)
                .map(|q| psi.iter().map(|p| w * y[q] * p).collect())
                .collect()
        })
        .collect();
    let mut coefficients = vec![vec![0.0; indices.len()]; nq];
    for c in &contributions {
        for q in 0..nq {
            for (a, v) in coefficients[q].iter_mut().zip(&c[q]) {
                *a += v;
            }
        }
    }
    Ok(PolynomialChaos {
        distributions: data.distributions.clone(),
        indices,
        coefficients,
    })
}

/// 95th percentiles of a surrogate from `samples` scrambled-Sobol points.
pub fn surrogate_p95(
    pce: &PolynomialChaos,
    samples: usize,
    seed: u64,
) -> Result<Vec<f64>, UqError> {
    let inputs: Vec<crate::dist::Input> = pce
        .distributions
        .iter()
        .enumerate()
        .map(|(i, d)| crate::dist::Input {
            name: format!("x{i}"),
            distribution: d.clone(),
            unit: None,
        })
        .collect();
    let pts = map_to_inputs(
        &unit_design(DesignKind::Sobol, samples, inputs.len(), seed)?,
        &inputs,
    );
    let vals: Vec<Vec<f64>> = pts.par_iter().map(|x| pce.evaluate(x)).collect();
    Ok((0..pce.coefficients.len())
        .map(|q| percentile(&vals.iter().map(|r| r[q]).collect::<Vec<_>>(), 95.0))
        .collect())
}

/// UDR value on the tensor grid node k: Σᵢ y_i\[kᵢ\] − (d − 1) y(μ).
pub fn udr_grid_value(data: &UnivariateData, k: &[usize]) -> Vec<f64> {
    let d = data.center.len();
    (0..data.y_center.len())
        .map(|q| {
            (0..d).map(|i| data.y[i][k[i]][q]).sum::<f64>() - (d as f64 - 1.0) * data.y_center[q]
        })
        .collect()
}

/// UDR estimate with `s.nodes` Gauss points per input (Rahman & Xu 2004): mean and variance
/// from the univariate data, the 95th percentile from the tensor surrogate sampled at
/// `s.percentile_samples` points.
pub fn udr(engine: &Engine, s: &UdrSettings) -> Result<UdrResult, UqError> {
    let data = univariate_runs(engine, s.nodes, false, "UDR")?;
    let d = data.center.len();
    let nq = data.y_center.len();
    let pce = tensor_surrogate(&data, &|k| udr_grid_value(&data, k), nq)?;
    let p95 = surrogate_p95(&pce, s.percentile_samples, s.seed)?;
    let risk = (0..nq)
        .map(|q| {
            let mut mean = -(d as f64 - 1.0) * data.y_center[q];
            let mut var = 0.0;
            for i in 0..d {
                let m: f64 = (0..s.nodes)
                    .map(|k| data.weights[i][k] * data.y[i][k][q])
                    .sum();
                let v: f64 = (0..s.nodes)
                    .map(|k| data.weights[i][k] * (data.y[i][k][q] - m).powi(2))
                    .sum();
                mean += m;
                var += v;
            }
            RiskMeasures {
                mean,
                std: var.sqrt(),
                p95: p95[q],
            }
        })
        .collect();
    Ok(UdrResult {
        risk,
        runs: data.runs,
    })
}

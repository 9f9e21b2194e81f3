//! The Kreisselmeier-Steinhauser (KS) aggregate of displacement magnitudes: the companion
//! script's "maximum displacement" (docs/design.md section 4, QoI reduction `ks`).
//!
//! For values g_i and a weight ρ > 0 \[1/m\] (Kreisselmeier & Steinhauser, *Systematic
//! control design by optimizing a vector performance index*, IFAC Proc. 12(7), 1979, eq. 4):
//!
//! KS_ρ(g) = (1/ρ) ln Σ_i exp(ρ g_i) = g_max + (1/ρ) ln Σ_i exp(ρ (g_i − g_max)),
//!
//! evaluated in the second form (no overflow). It bounds the maximum from above,
//! g_max ≤ KS_ρ(g) ≤ g_max + ln(n)/ρ for n values, and it nests: the KS of per-time KS values
//! at the same ρ is the KS over all values and times, which is how a unit's per-step output
//! `ks_displacement` and the reduction `ks` over the communication points give the script's
//! aggregate over every degree of freedom and time level (its weight, the script's 300, is
//! `post::KS_RHO`, beside that reduction).

/// KS_ρ of the magnitudes |x_i| (module docs) \[units of x\]; `None` for no values or a
/// weight that is not positive and finite.
pub fn ks_of_magnitudes(rho: f64, x: &[f64]) -> Option<f64> {
    if x.is_empty() || !(rho.is_finite() && rho > 0.0) {
        return None;
    }
    let max = x.iter().fold(0.0f64, |m, v| m.max(v.abs()));
    let sum: f64 = x.iter().map(|v| (rho * (v.abs() - max)).exp()).sum();
    Some(max + sum.ln() / rho)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn ks_lies_between_the_maximum_and_its_bound_and_nests() {
        let x = [0.01, -0.03, 0.029, 0.0, -0.0299];
        let ks = ks_of_magnitudes(300.0, &x).unwrap();
        assert!(ks > 0.03 && ks <= 0.03 + (x.len() as f64).ln() / 300.0);
        // One dominant entry: KS tends to the maximum as ρ grows.
        let sharp = ks_of_magnitudes(1e6, &x).unwrap();
        assert!((sharp - 0.03).abs() < 1e-5);
        // Nesting: KS over two halves' KS values equals the KS over all values.
        let (a, b) = x.split_at(2);
        let nested = ks_of_magnitudes(
            300.0,
            &[
                ks_of_magnitudes(300.0, a).unwrap(),
                ks_of_magnitudes(300.0, b).unwrap(),
            ],
        )
        .unwrap();
        assert!((nested - ks).abs() < 1e-15);
        assert_eq!(ks_of_magnitudes(0.0, &x), None);
        assert_eq!(ks_of_magnitudes(300.0, &[]), None);
    }
}

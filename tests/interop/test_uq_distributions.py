"""Input distributions of `gust-uq distribution` against scipy.stats: density and CDF at
points across the support, quantiles across (0, 1), mean, standard deviation and median.
"""

import numpy as np
import pytest
from scipy import stats

from conftest import gust_uq

P = [1e-6, 1e-3, 0.01, 0.05, 0.2, 0.5, 0.8, 0.95, 0.99, 0.999, 1 - 1e-6]

CASES = [
    ({"kind": "uniform", "lower": 4.0, "upper": 8.0}, stats.uniform(4.0, 4.0)),
    ({"kind": "normal", "mean": 50.0, "std": 5.0}, stats.norm(50.0, 5.0)),
    ({"kind": "lognormal", "mu": 0.3, "sigma": 0.6}, stats.lognorm(0.6, scale=np.exp(0.3))),
    ({"kind": "truncated_normal", "mean": 1.0, "std": 2.0, "lower": 0.0, "upper": 6.0},
     stats.truncnorm(-0.5, 2.5, loc=1.0, scale=2.0)),
    # Truncation far in the tail (the mass is Φ(−3)); the upper bound is effectively infinite.
    ({"kind": "truncated_normal", "mean": 0.0, "std": 1.0, "lower": 3.0, "upper": 1e6},
     stats.truncnorm(3.0, np.inf)),
    ({"kind": "beta", "alpha": 2.0, "beta": 5.0, "lower": 10.0, "upper": 14.0}, stats.beta(2.0, 5.0, loc=10.0, scale=4.0)),
    ({"kind": "beta", "alpha": 0.7, "beta": 0.5, "lower": 0.0, "upper": 1.0}, stats.beta(0.7, 0.5)),
    ({"kind": "triangular", "lower": 1.0, "mode": 1.5, "upper": 4.0}, stats.triang(0.5 / 3.0, loc=1.0, scale=3.0)),
    ({"kind": "triangular", "lower": 0.0, "mode": 0.0, "upper": 2.0}, stats.triang(0.0, loc=0.0, scale=2.0)),
]


@pytest.mark.parametrize("spec,ref", CASES, ids=[f"{c[0]['kind']}-{i}" for i, c in enumerate(CASES)])
def test_distribution_matches_scipy(spec, ref):
    lo, hi = ref.ppf(1e-4), ref.ppf(1 - 1e-4)
    x = np.linspace(lo, hi, 41)[1:-1].tolist()
    r = gust_uq(["distribution"], {"distribution": spec, "x": x, "p": P})
    np.testing.assert_allclose(r["pdf"], ref.pdf(x), rtol=1e-9, atol=1e-12)
    np.testing.assert_allclose(r["cdf"], ref.cdf(x), rtol=1e-9, atol=1e-12)
    np.testing.assert_allclose(r["quantile"], ref.ppf(P), rtol=1e-9, atol=1e-12)
    np.testing.assert_allclose([r["mean"], r["std"], r["median"]], [ref.mean(), ref.std(), ref.median()], rtol=1e-10, atol=1e-12)

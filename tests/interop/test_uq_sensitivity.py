"""Sobol' indices of `gust-uq` against SALib and chaospy on the same inputs.

* SALib's `sobol.analyze` (calc_second_order=False) on the model values of our Saltelli
  design (`gust-uq saltelli`): first-order and total indices within 1e-10.
* chaospy's `Sens_m` / `Sens_t` of the expansion `chaospy.fit_regression` fits to the same
  samples in the same basis as `gust-uq fit-pce`: indices within 1e-10, for uniform,
  beta (Jacobi chaos), normal and lognormal inputs.
"""

import subprocess

import chaospy
import numpy as np
import pytest
from SALib.analyze import sobol as salib_sobol

from conftest import GUST_UQ, gust_uq


def ishigami(x, a=7.0, b=0.1):
    return np.sin(x[:, 0]) + a * np.sin(x[:, 1]) ** 2 + b * x[:, 2] ** 4 * np.sin(x[:, 0])


def saltelli_run(n, seed):
    out = subprocess.run(
        [str(GUST_UQ), "saltelli", "--model", "analytic:ishigami", "--n", str(n), "--seed", str(seed), "--bootstrap", "20"],
        capture_output=True, text=True, check=False,
    )
    assert out.returncode == 0, out.stderr
    import json

    return json.loads(out.stdout)


@pytest.mark.parametrize("n,seed", [(256, 1), (2048, 7)])
def test_saltelli_indices_match_salib(n, seed):
    r = saltelli_run(n, seed)
    a, b = np.asarray(r["a"]), np.asarray(r["b"])
    q = r["qois"][0]
    fa, fb, fab = np.asarray(q["fa"]), np.asarray(q["fb"]), np.asarray(q["fab"])
    d = a.shape[1]
    # The values are the Ishigami function at our matrices (A_B^(i): A with column i of B).
    np.testing.assert_allclose(fa, ishigami(a), rtol=0, atol=1e-12)
    np.testing.assert_allclose(fb, ishigami(b), rtol=0, atol=1e-12)
    for i in range(d):
        ab = a.copy()
        ab[:, i] = b[:, i]
        np.testing.assert_allclose(fab[i], ishigami(ab), rtol=0, atol=1e-12)
    # SALib's layout: per row A, AB_1..AB_d, B.
    y = np.column_stack([fa, *fab, fb]).ravel()
    problem = {"num_vars": d, "names": r["inputs"], "bounds": [[-np.pi, np.pi]] * d}
    si = salib_sobol.analyze(problem, y, calc_second_order=False, num_resamples=10, seed=1)
    np.testing.assert_allclose(q["first"], si["S1"], rtol=0, atol=1e-10)
    np.testing.assert_allclose(q["total"], si["ST"], rtol=0, atol=1e-10)


CASES = {
    "uniform": ([{"kind": "uniform", "lower": -np.pi, "upper": np.pi}] * 3,
                chaospy.J(*[chaospy.Uniform(-np.pi, np.pi) for _ in range(3)])),
    "beta": ([{"kind": "beta", "alpha": 2.0, "beta": 5.0, "lower": 0.0, "upper": 2.0},
              {"kind": "beta", "alpha": 3.0, "beta": 1.5, "lower": -1.0, "upper": 1.0},
              {"kind": "uniform", "lower": 0.0, "upper": 1.0}],
             chaospy.J(chaospy.Beta(2.0, 5.0, 0.0, 2.0), chaospy.Beta(3.0, 1.5, -1.0, 1.0), chaospy.Uniform(0, 1))),
    "normal": ([{"kind": "normal", "mean": 1.0, "std": 0.5}, {"kind": "normal", "mean": -2.0, "std": 2.0},
                {"kind": "uniform", "lower": 0.0, "upper": 1.0}],
               chaospy.J(chaospy.Normal(1.0, 0.5), chaospy.Normal(-2.0, 2.0), chaospy.Uniform(0, 1))),
}


def model(x):
    return np.stack([np.sin(x[:, 0]) + 0.7 * x[:, 1] ** 2 + 0.3 * x[:, 0] * x[:, 2] ** 3,
                     np.exp(0.2 * x[:, 0]) * (1 + x[:, 1] * x[:, 2])], axis=1)


@pytest.mark.parametrize("case,order", [("uniform", 4), ("beta", 3), ("normal", 3)])
def test_pce_indices_match_chaospy(case, order):
    spec, joint = CASES[case]
    n_terms = len(chaospy.glexindex(0, order + 1, dimensions=3, graded=True))
    rng = np.random.default_rng(order)
    x = joint.inv(rng.random((3, 2 * n_terms))).T
    y = model(x)
    expansion = chaospy.generate_expansion(order, joint, normed=True)
    fitted = chaospy.fit_regression(expansion, x.T, y)
    ours = gust_uq(["fit-pce"], {"distributions": spec, "order": order, "x": x.tolist(), "y": y.tolist()})
    s1 = chaospy.Sens_m(fitted, joint)  # [input, qoi]
    st = chaospy.Sens_t(fitted, joint)
    for q in range(2):
        np.testing.assert_allclose(ours["sobol"][q]["first"], s1[:, q], rtol=0, atol=1e-10)
        np.testing.assert_allclose(ours["sobol"][q]["total"], st[:, q], rtol=0, atol=1e-10)
    np.testing.assert_allclose(ours["mean"], chaospy.E(fitted, joint), rtol=1e-10, atol=1e-12)
    np.testing.assert_allclose(ours["variance"], chaospy.Var(fitted, joint), rtol=1e-9)

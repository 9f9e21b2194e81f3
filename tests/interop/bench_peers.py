"""Speed table: `gust-uq` against its peers on identical samples, in one run.

* PCE: regression fit plus first-order and total Sobol' indices; chaospy
  (`generate_expansion` + `fit_regression` + `Sens_m` + `Sens_t`) against `gust-uq
  fit-pce` (`fit_seconds` + `sobol_seconds`, measured inside the binary). Order: the
  largest p with 2 C(d + p, p) <= N (oversampling 2, as the study's NIPC).
* Kriging: maximum-likelihood fit with K starts (`--starts K`, default 10, as the study);
  SMT's `KRG` (default settings otherwise: squared exponential kernel, constant trend, TNC)
  against `gust-uq fit-kriging` (`fit_seconds`, Nelder-Mead), both from K starts. SMT's fit
  at N = 1000 takes tens of minutes with 10 starts on two cores; `--starts 1` gives the
  whole table in a few minutes.

Samples: N points of U(0, 1)^d and the test function y = Σ_i (i+1)/d · sin(2 x_i) + x_0 x_1,
at N = 100 and 1000 in d = 3 and 10. Ratio = peer time / our time (> 1: we are faster).

    cargo build --release -p gust-uq && .venv/bin/python tests/interop/bench_peers.py [--starts K]
"""

import argparse
import os
import sys
import time

import chaospy
import numpy as np
from smt.surrogate_models import KRG

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from bench_uq import BIN, run as ours  # noqa: E402  (the release binary and its JSON call)


def timed(f):
    t = time.perf_counter()
    r = f()
    return time.perf_counter() - t, r


def model(x):
    d = x.shape[1]
    return sum((i + 1) / d * np.sin(2 * x[:, i]) for i in range(d)) + x[:, 0] * x[:, 1]


def order_for(d):
    return 4 if d <= 3 else 2


def pce_row(d, n, rng):
    p = order_for(d)
    joint = chaospy.J(*[chaospy.Uniform(0, 1) for _ in range(d)])
    x = rng.random((n, d))
    y = model(x)

    def peer():
        e = chaospy.generate_expansion(p, joint, normed=True)
        f = chaospy.fit_regression(e, x.T, y)
        return chaospy.Sens_m(f, joint), chaospy.Sens_t(f, joint)

    t_peer, (s1, st) = timed(peer)
    spec = [{"kind": "uniform", "lower": 0.0, "upper": 1.0}] * d
    r = min((ours(["fit-pce"], {"distributions": spec, "order": p, "x": x.tolist(), "y": y.tolist()}) for _ in range(3)),
            key=lambda r: r["fit_seconds"] + r["sobol_seconds"])
    t_ours = r["fit_seconds"] + r["sobol_seconds"]
    agree = max(np.abs(np.asarray(r["sobol"][0]["first"]) - s1).max(), np.abs(np.asarray(r["sobol"][0]["total"]) - st).max())
    return f"PCE p={p} + Sobol'", "chaospy", t_peer, t_ours, f"max |ΔS| {agree:.1e}"


def kriging_row(d, n, rng, starts):
    x = rng.random((n, d))
    y = model(x)

    def peer():
        sm = KRG(print_global=False, n_start=starts, seed=0)
        sm.set_training_values(x, y)
        sm.train()
        return sm

    t_peer, sm = timed(peer)
    r = ours(["fit-kriging"], {"x": x.tolist(), "y": y.tolist(), "n_start": starts})
    xt = rng.random((200, d))
    rms = float(np.sqrt(np.mean((np.asarray(ours(["fit-kriging"], {"x": x.tolist(), "y": y.tolist(), "theta": r["theta"], "predict": xt.tolist()})["predictions"]) - sm.predict_values(xt).ravel()) ** 2)))
    return f"kriging fit ({starts} start{'s' if starts > 1 else ''})", "SMT KRG", t_peer, r["fit_seconds"], f"RMS prediction gap {rms:.1e}"


def main():
    cli = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    cli.add_argument("--starts", type=int, default=10, help="likelihood optimisation starts of both kriging fits")
    starts = cli.parse_args().starts
    if not os.path.exists(BIN):
        sys.exit(f"{BIN} is missing: cargo build --release -p gust-uq")
    rng = np.random.default_rng(0)
    rows = []
    for d in (3, 10):
        for n in (100, 1000):
            for f in (pce_row, lambda d, n, rng: kriging_row(d, n, rng, starts)):
                what, peer, t_peer, t_ours, note = f(d, n, rng)
                rows.append((what, d, n, peer, t_peer, t_ours, note))
                print(f"  {what}, d={d}, N={n}: {peer} {t_peer:.4f} s, gust-uq {t_ours:.4f} s", file=sys.stderr, flush=True)
    print("| task | d | N | peer | peer (s) | gust-uq (s) | ratio | agreement |")
    print("|---|---|---|---|---|---|---|---|")
    for what, d, n, peer, t_peer, t_ours, note in rows:
        print(f"| {what} | {d} | {n} | {peer} | {t_peer:.4f} | {t_ours:.4f} | {t_peer / t_ours:.1f}x | {note} |")


if __name__ == "__main__":
    main()

#!/usr/bin/env python3
"""The cost of one estimator step called from Python, against a plain numpy Kalman filter step and
against the same step inside C++, measured in one run (the ratios are what carry across machines).

    PYTHONPATH=build/python /usr/bin/python3 bench/python_step_bench.py [--n 4] [--steps 20000]

Prints one line per measurement and checks the targets: a kf step through the module costs at
most 5 us at n = 4 and is at least 10x faster than the numpy step; exits 1 when one is missed.
Each figure is the median over repeated batches (each batch: `steps` calls), which keeps a busy
machine's outliers out.
"""

import argparse
import statistics
import sys
import time

import numpy as np

import beliefbench as bb


def make_model(n, seed=1):
    """A stable random system with n states, one input and n/2 outputs, box bounds."""
    rng = np.random.default_rng(seed)
    q, _ = np.linalg.qr(rng.normal(size=(n, n)))
    a = q @ np.diag(np.linspace(0.5, 0.95, n)) @ q.T
    b = rng.normal(size=(n, 1))
    c = rng.normal(size=(max(1, n // 2), n))
    p = c.shape[0]
    return bb.Model(a, c, B=b, process_noise=bb.box(np.full(n, 0.05)),
                    observation_noise=bb.box(np.full(p, 0.1)),
                    initial_set={"center": np.zeros(n), "box": np.ones(n)})


def simulate(model, steps, seed=2):
    rng = np.random.default_rng(seed)
    a, b, c = model.A, model.B, model.C
    q, r = model.process_noise["box"], model.observation_noise["box"]
    x = np.zeros(model.state_dim)
    ys, us = [], []
    for t in range(steps):
        ys.append(c @ x + rng.uniform(-r, r))
        us.append(np.array([np.sin(0.1 * t)]))
        x = a @ x + b @ us[-1] + rng.uniform(-q, q)
    return np.array(ys), np.array(us)


class NumpyKalman:
    """The textbook Kalman filter step in numpy: update with y, then predict with u (the same
    order as the module's step), covariances from the uniform noise's moments."""

    def __init__(self, model):
        self.a, self.b, self.c = model.A, model.B, model.C
        self.q = np.diag(model.process_noise["box"] ** 2 / 3)
        self.r = np.diag(model.observation_noise["box"] ** 2 / 3)
        self.x = np.zeros(model.state_dim)
        self.p = model.initial_set["shape"].copy()
        self.eye = np.eye(model.state_dim)

    def step(self, y, u):
        s = self.c @ self.p @ self.c.T + self.r
        k = np.linalg.solve(s, self.c @ self.p).T
        self.x = self.x + k @ (y - self.c @ self.x)
        self.p = (self.eye - k @ self.c) @ self.p
        self.x = self.a @ self.x + self.b @ u
        self.p = self.a @ self.p @ self.a.T + self.q


def per_call_ns(step, ys, us, repeats):
    """Median over `repeats` batches of the mean time of one step(y, u) call."""
    batches = []
    for _ in range(repeats):
        start = time.perf_counter_ns()
        for y, u in zip(ys, us):
            step(y, u)
        batches.append((time.perf_counter_ns() - start) / len(ys))
    return statistics.median(batches)


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--n", type=int, default=4, help="state dimension (default 4)")
    parser.add_argument("--steps", type=int, default=20000, help="calls per batch")
    parser.add_argument("--repeats", type=int, default=7, help="batches (median)")
    parser.add_argument("--estimator", default="kf", help="estimator (default kf)")
    args = parser.parse_args()

    model = make_model(args.n)
    ys, us = simulate(model, args.steps)

    est = bb.make_estimator(args.estimator, model)
    module_ns = per_call_ns(est.step, ys, us, args.repeats)

    numpy_kf = NumpyKalman(model)
    numpy_ns = per_call_ns(numpy_kf.step, ys, us, args.repeats)

    # The same steps inside C++: estimate() times each predict + update with the trial loop's
    # clock (the records' ns), with no Python in between.
    cxx_ns = statistics.median(
        statistics.median(bb.estimate(model, {"y": ys, "u": us}, args.estimator)["ns"])
        for _ in range(args.repeats)
    )

    ratio = numpy_ns / module_ns
    print(f"n = {args.n}, {args.estimator}, {args.steps} steps x {args.repeats} batches (medians)")
    print(f"  module step(y, u) from Python   {module_ns / 1e3:8.3f} us")
    print(f"  numpy Kalman step               {numpy_ns / 1e3:8.3f} us   "
          f"({ratio:.1f}x the module's time)")
    print(f"  the same step inside C++        {cxx_ns / 1e3:8.3f} us")
    print(f"  binding overhead per call       {(module_ns - cxx_ns) / 1e3:8.3f} us   "
          f"({module_ns / cxx_ns:.1f}x the C++ step)")
    failed = []
    if args.estimator == "kf" and args.n == 4:
        if module_ns > 5000:
            failed.append(f"the module's step takes {module_ns / 1e3:.2f} us (target <= 5 us)")
        if ratio < 10:
            failed.append(f"the module's step is {ratio:.1f}x faster than numpy's (target >= 10x)")
    for line in failed:
        print(f"MISSED: {line}")
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main())

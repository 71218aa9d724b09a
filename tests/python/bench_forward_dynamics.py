"""Same-run timing of cfsr's Python forward dynamics against Pinocchio's, from Python.

For each robot (example-robot-data ur5 and panda, plus the repository's dual-arm servicer)
both libraries load the same URDF on a free-flyer base with zero gravity. States are drawn
beforehand (numpy seed), then:

* per call: ``robot.forward_dynamics(q, v, tau)`` vs ``pin.aba(model, data, q, v, tau)``,
  both called directly on prebuilt argument tuples, each call timed alone with
  ``time.perf_counter_ns`` over many calls cycling through the precomputed states, the two
  libraries taking turns in blocks; the median is reported (includes all Python-call
  overhead) with the target ratio (benches/compare.py);
* batch: ``robot.forward_dynamics_batch`` over N = 10000 states vs a Python loop of
  ``robot.forward_dynamics`` and of ``pin.aba`` over the same states (median of repeats).

Prints a Markdown table. Run from the repository root after installing the package:
    .venv/bin/python tests/python/bench_forward_dynamics.py [--calls 20000] [--batch 10000]
"""

import argparse
import os
import platform
import statistics
import sys
import time
from pathlib import Path

import numpy as np
import pinocchio as pin

import cfsr

REPO_ROOT = Path(__file__).resolve().parents[2]
sys.path.insert(0, str(REPO_ROOT / "tests" / "fixtures"))
from gen_pinocchio import example_robot_data_dir, load_model, random_configuration  # noqa: E402

sys.path.insert(0, str(REPO_ROOT / "benches"))
from compare import PYTHON_PER_CALL_TARGET  # noqa: E402

# Range drawn for a one-coordinate joint without finite limits (gen_pinocchio.py refuses those).
UNLIMITED_RANGE = (-np.pi, np.pi)


def robots():
    erd = example_robot_data_dir()
    out = []
    if erd is not None:
        out.append(("ur5", erd / "ur_description/urdf/ur5_robot.urdf"))
        out.append(("panda", erd / "panda_description/urdf/panda.urdf"))
    out.append(("dual_arm", REPO_ROOT / "tests/fixtures/urdf/dual_arm_servicer.urdf"))
    return [(name, path) for name, path in out if path.is_file()]


def random_states(model, n, rng):
    qs = np.empty((n, model.nq))
    for k in range(n):
        qs[k] = random_configuration(model, rng, UNLIMITED_RANGE)
    return qs, rng.normal(size=(n, model.nv)), rng.normal(size=(n, model.nv))


def per_call_ns(cases, calls, rounds=10):
    """Median wall time (ns) of one call ``fn(*args[k])`` for each ``(fn, args)`` in ``cases``,
    each call timed alone.

    Both libraries are called the same way (their function on a prebuilt argument tuple, no
    Python wrapper in between), and they take turns in ``rounds`` blocks of calls, so that
    a change in machine load affects both alike."""
    samples = [[] for _ in cases]
    clock = time.perf_counter_ns
    for fn, args in cases:
        for a in args[:200]:  # warm-up
            fn(*a)
    for r in range(rounds):
        for (fn, args), out in zip(cases, samples):
            n = len(args)
            for k in range(r * calls // rounds, (r + 1) * calls // rounds):
                a = args[k % n]
                t0 = clock()
                fn(*a)
                out.append(clock() - t0)
    return [statistics.median(s) for s in samples]


def timed(fn, repeats):
    best = []
    for _ in range(repeats):
        t0 = time.perf_counter_ns()
        fn()
        best.append(time.perf_counter_ns() - t0)
    return statistics.median(best)


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--calls", type=int, default=20000, help="timed single calls per library")
    parser.add_argument("--batch", type=int, default=10000, help="N for the batch comparison")
    parser.add_argument("--repeats", type=int, default=5, help="repeats of each batch measurement")
    args = parser.parse_args()

    rng = np.random.default_rng(2024)
    per_call_rows = []
    batch_rows = []
    for name, urdf in robots():
        robot = cfsr.Robot.from_urdf(urdf)
        model = load_model(urdf)
        data = model.createData()
        qs, vs, ts = random_states(model, max(args.batch, 1000), rng)
        # Same answer first (so the timings compare equal work).
        for k in range(20):
            ref = pin.aba(model, data, qs[k], vs[k], ts[k])
            got = robot.forward_dynamics(qs[k], vs[k], ts[k])
            assert np.max(np.abs(got - ref)) <= 1e-9 * max(1.0, np.max(np.abs(ref))), name

        rows = [(qs[k], vs[k], ts[k]) for k in range(len(qs))]  # precomputed row views
        cfsr_ns, pin_ns = per_call_ns(
            [(robot.forward_dynamics, rows), (pin.aba, [(model, data, *row) for row in rows])], args.calls
        )
        per_call_rows.append((name, robot.nv, cfsr_ns, pin_ns))

        n = args.batch
        Q, V, T = (np.ascontiguousarray(x[:n]) for x in (qs, vs, ts))
        batch_ns = timed(lambda: robot.forward_dynamics_batch(Q, V, T), args.repeats)
        out = robot.forward_dynamics_batch(Q, V, T)
        loop_rows = [(Q[k], V[k], T[k]) for k in range(n)]

        def cfsr_loop():
            fd = robot.forward_dynamics
            return [fd(q, v, t) for q, v, t in loop_rows]

        def pin_loop():
            return [pin.aba(model, data, q, v, t).copy() for q, v, t in loop_rows]

        loop_ns = timed(cfsr_loop, max(1, args.repeats // 2))
        pin_loop_ns = timed(pin_loop, max(1, args.repeats // 2))
        assert np.array_equal(out, np.array(cfsr_loop())), "batch != loop"
        batch_rows.append((name, n, batch_ns, loop_ns, pin_loop_ns))

    cores = os.cpu_count()
    print(f"cfsr {cfsr.__version__}, pinocchio {pin.__version__}, numpy {np.__version__}, "
          f"Python {platform.python_version()}, {platform.machine()}, {cores} logical cores\n")
    print("Per call, median of %d calls (Python call overhead included):\n" % args.calls)
    print("| robot | nv | cfsr `forward_dynamics` (µs) | Pinocchio `pin.aba` (µs) | cfsr / Pinocchio | target |")
    print("|---|---:|---:|---:|---:|---:|")
    for name, nv, c, p in per_call_rows:
        verdict = "met" if c / p <= PYTHON_PER_CALL_TARGET else "not met"
        print(f"| {name} | {nv} | {c / 1e3:.2f} | {p / 1e3:.2f} | {c / p:.2f}× ({verdict}) | ≤ {PYTHON_PER_CALL_TARGET}× |")
    print(f"\nBatch of N states, median of {args.repeats} runs:\n")
    print("| robot | N | `forward_dynamics_batch` (ms) | cfsr Python loop (ms) | pin.aba Python loop (ms) "
          "| batch throughput (states/s) | batch speed-up vs cfsr loop |")
    print("|---|---:|---:|---:|---:|---:|---:|")
    for name, n, b, l, pl in batch_rows:
        print(f"| {name} | {n} | {b / 1e6:.2f} | {l / 1e6:.2f} | {pl / 1e6:.2f} | {n / (b / 1e9):,.0f} "
              f"| {l / b:.1f}× |")


if __name__ == "__main__":
    main()

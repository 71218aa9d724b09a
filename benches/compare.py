#!/usr/bin/env python3
"""Compare cfsr criterion timings with the Pinocchio C++ and MuJoCo reference timings.

Reads
  * criterion results: median.point_estimate (ns) of new/estimates.json. A
    benchmark is found by the "full_id" recorded in the new/benchmark.json next
    to it (criterion writes c.bench_function("aba/ur5") to <criterion>/aba_ur5/,
    a group "aba_chain" with parameter 7 to <criterion>/aba_chain/7/), or else
    at <criterion>/<id>/new/estimates.json;
  * target/pinocchio-bench.json written by benches/pinocchio/run.sh;
  * target/mujoco-bench.json written by benches/mujoco/run.sh;

and prints Markdown tables: for the "dynamics" suite the fixed-model
benchmarks against Pinocchio with their ratio targets and the ABA chain-length
sweep, plus a least-squares line ns = intercept + slope * n for each side of
the sweep; for the "simulation" suite the RK4 step against MuJoCo's mj_step; for
the "mission" suite one mission step and the built-in run's real-time factor.
Missing entries are shown as "—".

Usage: python benches/compare.py [--criterion DIR] [--pinocchio FILE] [--mujoco FILE]
                                 [--suites "dynamics simulation mission"]
"""

import argparse
import json
import sys
from pathlib import Path

MODELS = ["ur5", "panda", "servicer"]
# Algorithm -> maximum accepted cfsr/Pinocchio time ratio.
TARGETS = {"aba": 0.3, "crba": 0.5, "rnea": 0.35}
CHAIN_LENGTHS = range(1, 31)
# cfsr criterion id -> (MuJoCo harness id, maximum accepted cfsr/MuJoCo time ratio).
MUJOCO_TARGETS = {"rk4_step/ur5_env": ("mj_step_rk4/ur5", 0.3)}
MUJOCO_RANDOM_STATES = "mj_step_rk4/ur5_random_states"
SUITES = ("dynamics", "simulation", "mission")
# Simulated duration (s) of the built-in scenario the mission benchmarks fly, and the
# real-time factor targeted for the run with its MCAP log.
MISSION_DURATION_S = 150.0
MISSION_TARGET_REAL_TIME = 1000.0
# Maximum accepted cfsr/Pinocchio time ratio of one `Robot.forward_dynamics` call against
# `pin.aba` from Python (tests/python/bench_forward_dynamics.py reads it from here).
PYTHON_PER_CALL_TARGET = 0.35
MISSING = "—"


def criterion_medians(criterion_dir: Path) -> dict[str, float]:
    """Benchmark full id -> median ns, from every <dir>/new/estimates.json."""
    if not criterion_dir.is_dir():
        print(f"warning: {criterion_dir} not found (run cargo bench)", file=sys.stderr)
    medians = {}
    for estimates in criterion_dir.glob("**/new/estimates.json"):
        info = estimates.with_name("benchmark.json")
        if info.is_file():
            bench_id = json.loads(info.read_text())["full_id"]
        else:
            bench_id = estimates.parent.parent.relative_to(criterion_dir).as_posix()
        medians[bench_id] = json.loads(estimates.read_text())["median"]["point_estimate"]
    return medians


def load_reference(path: Path, producer: str) -> dict:
    """A reference harness's JSON ({"results": {id: ns}, ...}); empty results if missing."""
    if not path.is_file():
        print(f"warning: {path} not found (run {producer})", file=sys.stderr)
        return {"results": {}}
    return json.loads(path.read_text())


def fmt_ns(x: float | None) -> str:
    return MISSING if x is None else f"{x:.1f}"


def ratio(cfsr: float | None, pin: float | None) -> float | None:
    return None if cfsr is None or pin is None else cfsr / pin


def linear_fit(points: list[tuple[int, float]]) -> tuple[float, float, float] | None:
    """Least-squares (slope, intercept, R²) of y = intercept + slope * x."""
    if len(points) < 2:
        return None
    n = len(points)
    mean_x = sum(x for x, _ in points) / n
    mean_y = sum(y for _, y in points) / n
    sxx = sum((x - mean_x) ** 2 for x, _ in points)
    sxy = sum((x - mean_x) * (y - mean_y) for x, y in points)
    syy = sum((y - mean_y) ** 2 for _, y in points)
    slope = sxy / sxx
    intercept = mean_y - slope * mean_x
    r2 = sxy * sxy / (sxx * syy) if syy > 0 else 1.0
    return slope, intercept, r2


def ratio_cell(r: float | None, target: float) -> str:
    return MISSING if r is None else f"{r:.2f} ({'met' if r <= target else 'not met'})"


def fit_line(label: str, points: list[tuple[int, float]]) -> str:
    fit = linear_fit(points)
    if fit is None:
        return f"- {label}: {MISSING} (fewer than 2 points)"
    slope, intercept, r2 = fit
    return (
        f"- {label}: {slope:.2f} ns/joint, intercept {intercept:.1f} ns, "
        f"R² = {r2:.4f} ({len(points)} points)"
    )


def print_dynamics(cfsr_results: dict[str, float], pinocchio: dict) -> None:
    pin_results = pinocchio["results"]
    if "pinocchio_version" in pinocchio:
        print(f"Pinocchio {pinocchio['pinocchio_version']}, {pinocchio['compiler']}, "
              f"`{pinocchio['flags']}`\n")

    print("| benchmark | cfsr (ns) | Pinocchio C++ (ns) | ratio cfsr/Pinocchio | target |")
    print("|---|---:|---:|---:|---:|")
    for model in MODELS:
        for algo, target in TARGETS.items():
            bench_id = f"{algo}/{model}"
            cfsr = cfsr_results.get(bench_id)
            pin = pin_results.get(bench_id)
            r_cell = ratio_cell(ratio(cfsr, pin), target)
            print(f"| {bench_id} | {fmt_ns(cfsr)} | {fmt_ns(pin)} | {r_cell} | ≤ {target} |")

    print("\nABA chain sweep (free-flyer base + n revolute joints):\n")
    print("| n | cfsr (ns) | Pinocchio C++ (ns) | ratio |")
    print("|---:|---:|---:|---:|")
    cfsr_points, pin_points = [], []
    for n in CHAIN_LENGTHS:
        cfsr = cfsr_results.get(f"aba_chain/{n}")
        pin = pin_results.get(f"aba_chain/{n}")
        if cfsr is not None:
            cfsr_points.append((n, cfsr))
        if pin is not None:
            pin_points.append((n, pin))
        r = ratio(cfsr, pin)
        print(f"| {n} | {fmt_ns(cfsr)} | {fmt_ns(pin)} | {MISSING if r is None else f'{r:.2f}'} |")

    print("\nLinear fit ns = intercept + slope * n:\n")
    print(fit_line("cfsr", cfsr_points))
    print(fit_line("Pinocchio C++", pin_points))


def print_simulation(cfsr_results: dict[str, float], mujoco: dict) -> None:
    mj_results = mujoco["results"]
    if "mujoco_version" in mujoco:
        print(f"MuJoCo {mujoco['mujoco_version']} (PyPI wheel's libmujoco), mj_step with "
              f"integrator RK4, timestep {mujoco['timestep']} s, zero gravity, contacts disabled; "
              f"harness gcc {mujoco['compiler']} `{mujoco['flags']}`\n")
    print("| benchmark | cfsr (ns) | MuJoCo mj_step RK4 (ns) | ratio cfsr/MuJoCo | target |")
    print("|---|---:|---:|---:|---:|")
    for bench_id, (mj_id, target) in MUJOCO_TARGETS.items():
        cfsr, mj = cfsr_results.get(bench_id), mj_results.get(mj_id)
        print(f"| {bench_id} | {fmt_ns(cfsr)} | {fmt_ns(mj)} | {ratio_cell(ratio(cfsr, mj), target)} | ≤ {target} |")
    print(f"\nMuJoCo mj_step RK4 cycling through 1000 random states: "
          f"{fmt_ns(mj_results.get(MUJOCO_RANDOM_STATES))} ns")


def print_mission(cfsr_results: dict[str, float]) -> None:
    """The mission benchmarks: one step, and the whole built-in run without and with its log."""
    print("Built-in scenario (150 s at 50 Hz, controlled-floating capture, orbital environment), one core:\n")
    print("| benchmark | cfsr | real-time factor | target |")
    print("|---|---:|---:|---:|")
    step = cfsr_results.get("mission/step")
    print(f"| mission/step | {MISSING if step is None else f'{step / 1e3:.1f} µs'} | — | — |")
    for bench_id, target in (("mission/run", None), ("mission/run_mcap", MISSION_TARGET_REAL_TIME)):
        ns = cfsr_results.get(bench_id)
        factor = None if ns is None else MISSION_DURATION_S / (ns * 1e-9)
        time_cell = MISSING if ns is None else f"{ns / 1e6:.1f} ms"
        if target is None:
            factor_cell, target_cell = (MISSING if factor is None else f"{factor:.0f}×"), "—"
        else:
            met = factor is not None and factor >= target
            factor_cell = MISSING if factor is None else f"{factor:.0f}× ({'met' if met else 'not met'})"
            target_cell = f"≥ {target:.0f}× (≤ {MISSION_DURATION_S / target * 1e3:.0f} ms)"
        print(f"| {bench_id} | {time_cell} | {factor_cell} | {target_cell} |")


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--criterion", type=Path, default=Path("target/criterion"),
                        help="criterion output directory (default: target/criterion)")
    parser.add_argument("--pinocchio", type=Path, default=Path("target/pinocchio-bench.json"),
                        help="Pinocchio results (default: target/pinocchio-bench.json)")
    parser.add_argument("--mujoco", type=Path, default=Path("target/mujoco-bench.json"),
                        help="MuJoCo results (default: target/mujoco-bench.json)")
    parser.add_argument("--suites", default=" ".join(SUITES),
                        help=f"space-separated tables to print, of {', '.join(SUITES)} (default: all)")
    args = parser.parse_args()
    suites = args.suites.split()
    unknown = sorted(set(suites) - set(SUITES))
    if unknown:
        parser.error(f"unknown suite(s) {', '.join(unknown)}; choose from {', '.join(SUITES)}")

    cfsr_results = criterion_medians(args.criterion)
    for i, suite in enumerate(s for s in SUITES if s in suites):
        if i:
            print()
        if suite == "dynamics":
            print_dynamics(cfsr_results, load_reference(args.pinocchio, "benches/pinocchio/run.sh"))
        elif suite == "mission":
            print_mission(cfsr_results)
        else:
            print_simulation(cfsr_results, load_reference(args.mujoco, "benches/mujoco/run.sh"))


if __name__ == "__main__":
    main()

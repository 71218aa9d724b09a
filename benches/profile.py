#!/usr/bin/env python3
"""Profile the default mission with callgrind and write docs/performance.md.

Usage: python benches/profile.py [--cfsr target/release/cfsr] [--out docs/performance.md]

Runs `cfsr run --quiet` on the built-in scenario (MCAP log on) five times for the wall time,
then once under `valgrind --tool=callgrind`, whose instruction counts are deterministic (immune
to other load on the machine). The page lists, for the phases of a mission step and the
hottest functions, the instructions per step (inclusive and self) and the share of the run;
the microseconds per step are the measured wall time per step split in proportion to the
instruction counts (an estimate: instructions are not all equally fast).
"""

import argparse
import datetime
import os
import platform
import re
import resource
import subprocess
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parent.parent
# Mission steps of the built-in scenario: 150 s at dt = 0.02 s.
STEPS = 7500

# (label, function-name pattern) of the phases, inclusive of their callees.
PHASES = [
    ("whole run (`run_observed`)", r"::run_observed$"),
    ("RK4 step (`MissionRun::advance`: 4 stages)", r"MissionRun::advance$"),
    ("controller at the 5 evaluations (`Controller::compute_sharing`)", r"Controller::compute(_sharing)?$"),
    ("hybrid dynamics (RNEA + CRBA + solve)", r"hybrid::hybrid_dynamics_from_joint_placements$"),
    ("ABA of the simulator (after its joint placements)", r"dynamics::aba::aba_from_joint_placements$"),
    ("orbital environment forces", r"Environment as cfsr_core::integrate::ForceProvider>::forces$"),
    ("whole-body IK (`resolved_rates`)", r"ik::resolved_rates_from_placements$"),
    ("forward kinematics", r"kinematics::forward::forward_kinematics$"),
    ("joint placements (all algorithms)", r"update_joint_placements$"),
    ("step evaluation (`MissionRun::evaluate`: controller, reaction, metrics)", r"MissionRun::evaluate$"),
    ("MCAP log (`Logger::sample`)", r"Logger as cfsr::mission::flight::RunObserver>::sample$"),
    ("JSON number formatting (log)", r"write_to_zmij_buffer$"),
    ("log chunk compression (zstd, on a worker thread: outside the run's total)", r"ZSTDMT_compressionJob$"),
]

LINE = re.compile(r"^\s*([\d,]+)\s+\(\s*[\d.]+%\)\s+(?:\S*?:)?(.+?)\s+\[[^\]]*\]\s*$")


def annotate(out: Path, inclusive: bool) -> list[tuple[int, str]]:
    """(instructions, function) rows of `callgrind_annotate` for the profile `out`."""
    text = subprocess.run(
        ["callgrind_annotate", f"--inclusive={'yes' if inclusive else 'no'}", "--threshold=100", str(out)],
        capture_output=True,
        text=True,
        check=True,
    ).stdout
    rows = []
    for line in text.splitlines():
        m = LINE.match(line)
        if m and "PROGRAM TOTALS" not in line:
            rows.append((int(m.group(1).replace(",", "")), m.group(2)))
    return rows


def wall_time(cfsr: Path, log: Path) -> tuple[float, float]:
    """Best of five wall times and of five CPU times (user + system, all threads), in s, of
    `cfsr run --quiet` of the built-in scenario."""
    best, best_cpu = float("inf"), float("inf")
    for _ in range(5):
        before = resource.getrusage(resource.RUSAGE_CHILDREN)
        start = time.perf_counter()
        subprocess.run([str(cfsr), "run", "--quiet", "--mcap", str(log)], check=True, stdout=subprocess.DEVNULL)
        best = min(best, time.perf_counter() - start)
        after = resource.getrusage(resource.RUSAGE_CHILDREN)
        best_cpu = min(best_cpu, after.ru_utime - before.ru_utime + after.ru_stime - before.ru_stime)
    return best, best_cpu


def short(name: str) -> str:
    """A function name without generic noise, for the table."""
    return name.replace("|", "\\|")[:110]


def page(cfsr: Path, wall_s: float, cpu_s: float, inclusive: list, exclusive: list) -> str:
    """The Markdown page."""
    total = max(n for n, _ in inclusive)
    run = next(n for n, f in inclusive if re.search(PHASES[0][1], f))
    per_step_us = wall_s / STEPS * 1e6
    us = lambda n: per_step_us * n / run  # noqa: E731
    lines = [
        "| phase | instructions / step | share of the run | ≈ µs / step |",
        "|---|---:|---:|---:|",
    ]
    for label, pattern in PHASES:
        n = sum(c for c, f in inclusive if re.search(pattern, f))
        lines.append(f"| {label} | {n / STEPS:,.0f} | {100 * n / run:.1f} % | {us(n):.1f} |")
    hot = ["| function (self) | instructions / step | share of the run |", "|---|---:|---:|"]
    for n, f in exclusive[:20]:
        hot.append(f"| `{short(f)}` | {n / STEPS:,.0f} | {100 * n / run:.1f} % |")
    date = datetime.datetime.now(datetime.timezone.utc).strftime("%Y-%m-%d %H:%M UTC")
    cpu = next(
        (l.split(":", 1)[1].strip() for l in Path("/proc/cpuinfo").read_text().splitlines() if l.startswith("model name")),
        platform.machine(),
    )
    return f"""# Performance

Where the time of a mission step goes, and how to measure it. This page is generated by
`benches/profile.py` (callgrind instruction counts, deterministic) from the built-in scenario
(`cfsr run --quiet`: 150 s at 50 Hz, controlled-floating approach and capture, orbital
environment, MCAP log on). The benchmark tables against Pinocchio and MuJoCo are in
[benchmarks.md](benchmarks.md).

| run | |
|---|---|
| command | `python benches/profile.py` (binary `{cfsr.relative_to(ROOT) if cfsr.is_relative_to(ROOT) else cfsr}`) |
| machine | {cpu}, {os.cpu_count()} logical cores |
| wall time of the run | {wall_s:.3f} s (best of 5): {per_step_us:.1f} µs per step, {150.0 / wall_s:.0f}× real time |
| CPU time of the run | {cpu_s:.3f} s (best of 5, user + system, every thread) |
| instructions | {total:,} in all, {run / STEPS:,.0f} per step |
| date | {date} |

## Phases of a step

Inclusive counts (a phase includes what it calls; the rows overlap). One mission step is one
evaluation of the controller at the current state (with the arm's reaction on the base, the
metrics and the log sample) and one RK4 step, whose four stages each evaluate the controller
(hybrid dynamics for the torques, IK for the references) and the simulator's ABA with the
orbital forces on every body.

{chr(10).join(lines)}

## Hottest functions

Self counts (without callees); `memset`/`memcpy` are the C library's, charged to their callers
in the phases above.

{chr(10).join(hot)}

## Where the remaining time goes

- **One forward pass and one force evaluation per RK4 stage.** At each stage the controller
  evaluates the forward kinematics and the orbital forces on every body for its feed-forward
  and hands them to the simulator's ABA at the same state (`Controller::compute_sharing`,
  `integrate::rk4_step_sharing`, `Simulator::step_sharing`); the step evaluation reuses the
  controller's forces for the arm's reaction and reads the end effector from the pass it has.
  A step runs 7 forward kinematics passes and 5 force evaluations, with the same results
  bit for bit as evaluating them in each stage.
- **What a stage still computes.** The controller's hybrid dynamics (an RNEA and a CRBA and
  the solve), its whole-body IK with the end-effector Jacobian, and the simulator's ABA are
  the rows "hybrid dynamics", "whole-body IK" and "ABA of the simulator": most of the run.
  Inside the controller one placement pass serves them all: the IK's frame Jacobian, the
  generalized Jacobian and the hybrid dynamics read the joint placements its forward
  kinematics left in `Data` (crate-internal `*_from_placements` entry points). The
  simulator's ABA keeps its own pass, since it works on the simulator's `Data`.
- **The step evaluation** repeats the controller at the step's state for the metrics and the
  log. The first RK4 stage is at the same configuration but at the simulator's clock (a sum
  of `dt`, not `k dt`) and on a re-normalised quaternion, so reusing its output would change
  results in the last bits: not done.
- **The MCAP log.** The per-step Foxglove messages write their JSON text straight into one
  reused buffer (keys as literal bytes, numbers through serde_json's shortest round-trip
  formatter, so the bytes are serde_json's), and the numeric topics are typed structs. What
  remains is mostly formatting the numbers ("JSON number formatting") and copying the
  messages into the chunk; the zstd compression of the chunks runs on a worker thread (its
  row is outside the run's total, but counts on one core). It compresses at level 1, which
  on these logs is faster than the default level 3 and smaller (the built-in run's messages
  in 1 MiB blocks, `zstd -b1` and `-b3`: 11.8 MB to 1.49 MB at 110 MB/s and to 1.66 MB at
  57 MB/s; in the run, a quarter fewer compression instructions and a 9 % smaller file); the
  negative levels are faster still but 1.7 times larger. A binary message encoding would remove most of the formatting and the copies, but
  changes the log's schemas.
- **The generic algorithms**, per call on the 9-joint panda (callgrind, x86-64-v3 build of
  `cargo bench --bench dynamics`; ur5 and the default servicer scale with their joints):
  - ABA about 11,200 instructions: joint placements 1,720, the nine body inertias into base
    coordinates 1,575 (175 each), placements relative to the base 753, the base's 6×6 solve
    743, and the three recursions about 6,430 (about 700 a joint: `I^A S`, the rank-one
    downdate, `I^A c`, the sum into the parent). The articulated inertias store their
    symmetric 3×3 blocks as lower triangles.
  - RNEA about 6,900: placements 1,720 and the two recursions 5,170 (about 570 a joint,
    about 300 floating-point operations: two motion transforms, two inertia products, a
    force cross product and a force transform).
  - CRBA about 6,670: placements 1,720, composition relative to the base 753, body inertias
    into base coordinates 1,575, composite sums and the entries of H 2,626.
  - Each joint's axis direction (x, y, z or general) is classified once when the model is
    built (`Model::add_joint`, so also `Model::from_blob`): the joint rotation mixes two
    columns, and `S q̇`, `Sᵀ f`, the joint-twist cross product and `X S` pick components
    instead of multiplying by exact zeros. That took 2–4 % off each algorithm, with the
    same values.
  - Tried without gain: forcing inline the joint-twist cross product and the inverse
    motion transform (ABA 11,223 → 11,219, RNEA 5,169 → 5,232 instructions), forming R I Rᵀ
    as two whole 3×3 products (+300 a call), a runtime z-axis test per call (the test costs
    what it saves).
  - What is left is the arithmetic of the recursions: against Pinocchio's Eigen code, which
    vectorises its 6-vector and 3×3 operations, nalgebra's 3-vectors mostly do not. Next
    steps, not built: the ABA's articulated inertia made straight from the body inertia
    (one conversion instead of two), one triangle of H written and mirrored, a
    structure-of-arrays or SIMD layout, or a model-specialised module generated for one
    robot with its constants folded.
- **The orbital environment** ("orbital environment forces", about 4,200 instructions per
  evaluation on the default servicer) is per body: the CoM in LVLH, the differential gravity
  (the target's `|R_t|²` and `μ/|R_t|³` made once per evaluation), the gravity-gradient
  torque in body axes with the body's inertia about its CoM, and the conversion into body
  coordinates. The target's state (Keplerian orbit: the perifocal rotation made once when
  the orbit is built, no Newton iteration on a circular orbit) is about 400 instructions of
  it; five evaluations a step at three distinct times, so a per-time cache would save about
  800 instructions a step (0.3 %), not worth a second way into the environment.
- **The RK4 step around its stages** (integrator state updates, the quaternion and joint
  `(cos, sin)` normalisation, the configuration rate) is a few thousand instructions a step.
  Without a controller that shares its forces (the `--bench simulation` step), a stage runs
  one forward kinematics pass for the forces and the ABA reads its joint placements
  (crate-internal `aba_from_joint_placements`): one placement pass per stage. Callgrind of
  `--bench rk4_step --profile-time 3` (portable build, 7,627 steps of ur5 with the orbital
  environment): about 71,700 instructions a step (77,000 with a second placement pass),
  of which the four ABAs 35,200 (49 %), the four force evaluations 14,800 (21 %), the four
  forward kinematics passes 13,700 (19 %), `memset` 2,700 and the integrator's own updates
  about 5,000. MuJoCo's RK4 `mj_step` on the same model takes about 1.6 times as long, so
  the 0.3× target needs the ABA and the per-body forces at about half their cost: the
  generic-algorithm items above.
- **A Python call** (`Robot.forward_dynamics` on ur5; callgrind of a Python loop of 20,000
  calls, about 11,800 instructions a call): the core's ABA 9,924 (84 %), the output numpy
  array ≈ 610, the argument checks 283, argument parsing, the workspace lock and the method
  body ≈ 240, the pyo3 entry ≈ 50, the interpreter's loop and call ≈ 300. Contiguous
  float64 `q`, `v` and `tau` are read in place (no copies); other inputs take the converting
  path with the same errors. A binding that cost nothing would be at about 0.39× of
  `pin.aba`, so the Python figure follows the ABA's. Tried without a measurable gain: reading
  the array fields directly (about 150 instructions), caching the float64 dtype (about 50)
  and a lock-free workspace (about 20).

## Allocations

A mission step allocates nothing on the heap once the run has started: the workspaces
(`Data`) are made once per run, fixed-size buffers live on the stack, and the per-step series,
kept only for a caller that asks for it, are reserved for the whole run when it starts. `tests/allocations.rs` counts allocations with a
counting global allocator over every step of the built-in scenario and fails on any. The core
(`cfsr-core`) never allocates. With the MCAP log (`cfsr run`), a step without a log sample
allocates nothing either (also counted by `tests/allocations.rs`), and neither do most
logged samples: the marker messages (`/markers`, `/arrows`, `/trail`) keep their scene
entities from one sample to the next and rewrite them in place, and the message text goes
into one reused buffer. What still allocates is inside the `mcap` writer: its per-chunk
message indexes grow as a chunk fills (a few allocations now and then) and a closing chunk
(about 35 allocations, once per MiB of messages, or at the flush every 500 ms); and the
trail keyframe's list while the trail grows.

## How to profile

- `python benches/profile.py [--cfsr BINARY]` rebuilds nothing: build `cargo build --release`
  first. It needs `valgrind` (Debian package `valgrind`).
- `valgrind --tool=callgrind target/release/cfsr run --quiet` then `callgrind_annotate
  --inclusive=yes callgrind.out.*` for the full tree; `--tree=caller` shows who calls `memset`.
- `perf record -g target/release/cfsr run --quiet` (Debian package `linux-perf`) samples real
  time on an idle machine.
- The dynamics alone: `cargo bench --bench dynamics`, `--bench simulation` (one RK4 step),
  `--bench mission` (one mission step, with and without the log).
"""


def main() -> int:
    """Profile, then write the page."""
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--cfsr", type=Path, default=ROOT / "target/release/cfsr")
    parser.add_argument("--out", type=Path, default=ROOT / "docs/performance.md")
    args = parser.parse_args()
    if not args.cfsr.exists():
        print(f"profile.py: error: {args.cfsr} not found (cargo build --release)", file=sys.stderr)
        return 1
    with tempfile.TemporaryDirectory() as tmp:
        log = Path(tmp) / "run.mcap"
        wall_s, cpu_s = wall_time(args.cfsr, log)
        out = Path(tmp) / "callgrind.out"
        subprocess.run(
            ["valgrind", "--tool=callgrind", f"--callgrind-out-file={out}", str(args.cfsr), "run", "--quiet",
             "--mcap", str(log)],
            check=True,
            stdout=subprocess.DEVNULL,
            stderr=subprocess.DEVNULL,
        )
        text = page(args.cfsr.resolve(), wall_s, cpu_s, annotate(out, True), annotate(out, False))
    args.out.write_text(text)
    print(f"wrote {args.out}")
    return 0


if __name__ == "__main__":
    sys.exit(main())

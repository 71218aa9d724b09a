"""Compares the firmware's numbers (QEMU) with the host's and writes the onboard figures.

Every `value <model> <call> <index> <bits>` line of the firmware must have the same key on the
host and agree within 1e-12 relative (bit-identical is reported separately); both runs must
end with `end`. The figures (instructions and stack per call, static memory, code size) go to
--figures, and with --write-docs between the markers of docs/onboard.md; --docs alone checks
that the page's figure table names every call the firmware ran.
"""

import argparse
import datetime
import math
import platform
import re
import struct
import subprocess
import sys

RELATIVE_TOLERANCE = 1e-12
BEGIN = "<!-- onboard-figures:begin -->"
END = "<!-- onboard-figures:end -->"
# Symbol-name prefixes of the code-size breakdown (after LTO, by the name each function kept).
GROUPS = [
    ("cfsr-core", ("cfsr_core::", "<cfsr_core::")),
    ("nalgebra", ("nalgebra::", "<nalgebra::", "simba::", "<simba::")),
    ("libm", ("libm::",)),
    ("soft-float f64 (compiler_builtins)", ("__aeabi_", "compiler_builtins::", "__adddf3", "__muldf3", "__divdf3")),
    ("firmware, cortex-m-rt, semihosting", ("cfsr_firmware::", "<cfsr_firmware::", "cortex_m", "<cortex_m", "Reset", "main")),
]


def parse(path):
    """The values {(model, call, index): f64}, figures and raw lines of one run."""
    values, figures, lines = {}, {}, []
    with open(path, encoding="utf-8") as f:
        for line in f:
            line = line.rstrip("\n")
            lines.append(line)
            parts = line.split()
            if parts[:1] == ["value"] and len(parts) == 5:
                bits = int(parts[4], 16)
                values[(parts[1], parts[2], int(parts[3]))] = struct.unpack("<d", struct.pack("<Q", bits))[0]
            elif parts[:1] in (["stack_bytes"], ["ticks"]) and len(parts) == 4:
                figures[(parts[0], parts[1], parts[2])] = int(parts[3])
    return values, figures, lines


def compare(host, firmware):
    """Fails (exit 1) unless both runs have the same keys and agree; returns (n, identical, max rel)."""
    missing = sorted(set(host) ^ set(firmware))
    if missing:
        sys.exit(f"host and firmware printed different results, e.g. {missing[:5]}")
    if not host:
        sys.exit("no results printed")
    identical, worst, worst_key = 0, 0.0, None
    for key, h in host.items():
        fw = firmware[key]
        if not (math.isfinite(h) and math.isfinite(fw)):
            sys.exit(f"{key}: non-finite result (host {h}, firmware {fw})")
        if struct.pack("<d", h) == struct.pack("<d", fw):
            identical += 1
            continue
        rel = abs(h - fw) / max(abs(h), abs(fw))
        if rel > worst:
            worst, worst_key = rel, key
    if worst > RELATIVE_TOLERANCE:
        sys.exit(f"{worst_key}: relative difference {worst:.3e} > {RELATIVE_TOLERANCE:g}")
    return len(host), identical, worst


def code_size(elf):
    """(.text bytes, [(group, bytes)]) of the firmware ELF."""
    sections = subprocess.run(["arm-none-eabi-size", "-A", elf], capture_output=True, text=True, check=True).stdout
    text = next(int(line.split()[1]) for line in sections.splitlines() if line.startswith(".text"))
    nm = subprocess.run(["arm-none-eabi-nm", "-C", "-S", "--size-sort", elf], capture_output=True, text=True, check=True)
    sizes = dict.fromkeys([g for g, _ in GROUPS] + ["core and other"], 0)
    for line in nm.stdout.splitlines():
        m = re.match(r"^[0-9a-f]+ ([0-9a-f]+) [tTwW] (.*)$", line)
        if not m:
            continue
        size, name = int(m.group(1), 16), m.group(2)
        group = next((g for g, prefixes in GROUPS if name.startswith(prefixes)), "core and other")
        sizes[group] += size
    return text, list(sizes.items())


def panic_line(path):
    """The figure line on panic paths, from panic_paths.py's output."""
    per_file = {}
    with open(path, encoding="utf-8") as f:
        for line in f:
            site, count = line.split()
            file = site.rsplit(":", 1)[0]
            per_file[file] = per_file.get(file, 0) + int(count)
    if not per_file:
        return "- Panic paths: none; the release firmware links with a panic handler that calls an undefined symbol."
    files = ", ".join(f"`{p.removeprefix('crates/cfsr-core/src/')}` {n}" for p, n in sorted(per_file.items()))
    return f"- Panic paths: {sum(per_file.values())} reachable panic call sites remain (bounds checks), in {files}."


def figures_block(args, fig, lines, n, identical, worst):
    """The Markdown block of figures."""
    calibration = next(line for line in lines if line.startswith("calibration "))
    _, _, insns, _, ticks = calibration.split()
    per_tick = int(insns) / int(ticks)
    sizes = next(line for line in lines if line.startswith("sizes ")).split()
    static = dict(zip(sizes[1::2], (int(x) for x in sizes[2::2])))
    text, groups = code_size(args.elf)
    models = list(dict.fromkeys(m for (_, m, _) in fig))
    calls = list(dict.fromkeys(c for (_, _, c) in fig))
    date = datetime.datetime.now(datetime.timezone.utc).strftime("%Y-%m-%d")
    out = [
        BEGIN,
        f"Generated by `tests/onboard/run.sh` on {date}: firmware built with "
        f"`cargo build --release --target thumbv7em-none-eabihf` (LTO, codegen-units 1, panic abort), run on "
        f"{args.qemu}, `-machine mps2-an386 -cpu cortex-m4 -icount shift=0`; host {platform.machine()}.",
        "",
        f"- Results: {n} numbers, {identical} bit-identical to the host, largest relative difference "
        f"{worst:.1e} (tolerance {RELATIVE_TOLERANCE:g}).",
        f"- Instructions: SysTick ticks × {per_tick:g} instructions per tick (calibrated by a loop of "
        f"{int(insns):,} instructions), so each count is exact to ±{per_tick:g}.",
        f"- Static memory (bytes, `size_of` on the target): `Model` {static['model']:,}, `Data` {static['data']:,}, "
        f"the firmware's workspace (two `Data`, state) {static['workspace']:,}; the ur5 model blob {static['blob']:,}.",
        panic_line(args.panic_paths),
        f"- Code size: `.text` {text:,} bytes in all; by symbol name after LTO inlining: "
        + ", ".join(f"{g} {b:,}" for g, b in groups if b)
        + ".",
        "",
        "| call | " + " | ".join(f"{m} instructions | {m} stack (bytes)" for m in models) + " |",
        "|---|" + "---:|---:|" * len(models),
    ]
    for call in calls:
        cells = []
        for m in models:
            cells.append(f"{round(fig[('ticks', m, call)] * per_tick):,}")
            cells.append(f"{fig[('stack_bytes', m, call)]:,}")
        out.append(f"| `{call}` | " + " | ".join(cells) + " |")
    out.append(END)
    return "\n".join(out) + "\n", calls


def main():
    """Compares, writes the figures, checks or rewrites the docs block."""
    p = argparse.ArgumentParser(description=__doc__)
    p.add_argument("--host", required=True)
    p.add_argument("--firmware", required=True)
    p.add_argument("--elf", required=True)
    p.add_argument("--qemu", required=True, help="the QEMU version line")
    p.add_argument("--panic-paths", required=True, help="the sites panic_paths.py found")
    p.add_argument("--figures", required=True)
    p.add_argument("--docs", required=True, help="docs/onboard.md, whose figure block must name every call")
    p.add_argument("--write-docs", help="rewrite the figure block of this page")
    args = p.parse_args()

    host, _, host_lines = parse(args.host)
    firmware, fig, fw_lines = parse(args.firmware)
    for name, lines in (("host", host_lines), ("firmware", fw_lines)):
        if lines[-1:] != ["end"]:
            sys.exit(f"the {name} run did not finish: last line {lines[-1:]}")
    n, identical, worst = compare(host, firmware)
    block, calls = figures_block(args, fig, fw_lines, n, identical, worst)
    with open(args.figures, "w", encoding="utf-8") as f:
        f.write(block)
    print(f"{n} numbers agree ({identical} bit-identical, largest relative difference {worst:.1e})")
    print(block)

    if args.write_docs:
        with open(args.write_docs, encoding="utf-8") as f:
            page = f.read()
        start, stop = page.index(BEGIN), page.index(END) + len(END) + 1
        with open(args.write_docs, "w", encoding="utf-8") as f:
            f.write(page[:start] + block + page[stop:])
    with open(args.docs, encoding="utf-8") as f:
        page = f.read()
    if BEGIN not in page or END not in page:
        sys.exit(f"{args.docs} has no figure block ({BEGIN} ... {END})")
    documented = page[page.index(BEGIN) : page.index(END)]
    absent = [c for c in calls if f"| `{c}` |" not in documented]
    if absent:
        sys.exit(f"{args.docs} has no figures for {absent}: run CFSR_WRITE_DOCS=1 tests/onboard/run.sh")


if __name__ == "__main__":
    main()

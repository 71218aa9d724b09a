"""Lists the panic paths left in a firmware ELF linked with `--cfg cfsr_find_panics`.

A panic path is a call from non-`core` code into a function that can reach the panic
handler (`core::panicking::*`, slice index failures, `unwrap` failures ...). Each call site
is attributed through the inline chain of the debug info (`addr2line -i`) to the innermost
frame in this repository's sources, so a bounds check inlined from `core` into
`crates/cfsr-core/src/dynamics/rnea.rs` counts for rnea.rs. Prints `<file>:<line> <count>`,
one line per site, sorted; nothing when the firmware has no panic path.

Usage: panic_paths.py ELF REPO_ROOT
"""

import collections
import re
import subprocess
import sys

HANDLERS = ("rust_begin_unwind", "__rustc::rust_begin_unwind")


def call_graph(elf):
    """({function: {callee}}, [(caller, callee, address)]) from the disassembly."""
    asm = subprocess.run(
        ["arm-none-eabi-objdump", "-d", "-C", "--no-show-raw-insn", elf], capture_output=True, text=True, check=True
    ).stdout
    calls, sites, func = collections.defaultdict(set), [], None
    for line in asm.splitlines():
        m = re.match(r"^[0-9a-f]+ <(.*)>:$", line)
        if m:
            func = m.group(1)
            continue
        m = re.match(r"^\s*([0-9a-f]+):\s+b[a-z.]*\s+[0-9a-f]+ <([^>+]*)(\+0x[0-9a-f]+)?>", line)
        if m and func and m.group(2) != func:
            calls[func].add(m.group(2))
            sites.append((func, m.group(2), m.group(1)))
    return calls, sites


def is_core(name):
    """Whether a function belongs to `core` (or is the panic handler)."""
    return name.startswith(("core::", "<core::", "<&", "<f64 as core::")) or name in HANDLERS


def main():
    """Prints every panic-path site of the ELF."""
    elf, root = sys.argv[1], sys.argv[2].rstrip("/") + "/"
    calls, sites = call_graph(elf)
    callers = collections.defaultdict(set)
    for caller, callees in calls.items():
        for callee in callees:
            callers[callee].add(caller)
    # Functions of core that reach the handler (or `core::panicking`, into which the handler
    # may be inlined) through core only.
    roots = set(HANDLERS) | {f for f in calls if f.startswith("core::panicking::")}
    panicking, stack = set(roots), list(roots)
    while stack:
        for caller in callers[stack.pop()]:
            if caller not in panicking and is_core(caller):
                panicking.add(caller)
                stack.append(caller)
    addresses = [a for caller, callee, a in sites if callee in panicking and not is_core(caller)]
    if not addresses:
        return
    lines = subprocess.run(
        ["arm-none-eabi-addr2line", "-i", "-a", "-e", elf, *addresses], capture_output=True, text=True, check=True
    ).stdout.splitlines()
    counts, chain = collections.Counter(), []
    for line in lines + ["0x"]:
        if line.startswith("0x"):
            own = [frame for frame in chain if frame.startswith(root)]
            if chain:
                counts[(own[0][len(root) :] if own else chain[0]).split(" ")[0]] += 1
            chain = []
        else:
            chain.append(line)
    for site, n in sorted(counts.items()):
        print(site, n)


if __name__ == "__main__":
    main()

"""Fails when the firmware has more panic paths in a source file than the allowed list says.

Both files hold `<path>:<line> <count>` (found) and `<path> <count>` (allowed) lines; the
allowed counts only go down: a file above its count (or absent from the list) fails, one below
it is reported so the list can be lowered. An empty list means no panic path at all.

Usage: check_panics.py FOUND ALLOWED
"""

import collections
import sys


def main():
    """Compares the found panic sites, per file, with the allowed counts."""
    found = collections.Counter()
    with open(sys.argv[1], encoding="utf-8") as f:
        for line in f:
            site, count = line.split()
            found[site.rsplit(":", 1)[0]] += int(count)
    allowed = collections.Counter()
    with open(sys.argv[2], encoding="utf-8") as f:
        for line in f:
            if line.strip() and not line.startswith("#"):
                path, count = line.split()
                allowed[path] = int(count)
    over = {p: (n, allowed[p]) for p, n in found.items() if n > allowed[p]}
    for path, (n, limit) in sorted(over.items()):
        print(f"{path}: {n} reachable panic sites, {limit} allowed", file=sys.stderr)
    for path in sorted(p for p in allowed if found[p] < allowed[p]):
        print(f"note: {path} is down to {found[path]} panic sites (allowed {allowed[path]}): lower the list")
    print(f"{sum(found.values())} reachable panic sites in the firmware ({sum(allowed.values())} allowed)")
    if over:
        sys.exit("new panic paths: see above (tests/onboard/panic_paths.py lists them by line)")


if __name__ == "__main__":
    main()

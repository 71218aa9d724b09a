"""The ``cfsr`` command line from Python: ``python -m cfsr ...`` and the ``cfsr`` console script.

Runs the same program as the Rust ``cfsr`` binary (``cfsr --help`` lists the commands).
``cfsr campaign FILE --scheduler tcp://HOST:PORT [--out DIR] [--chunk N]`` runs the campaign's
chunks as tasks on that Dask cluster (``cfsr.campaign.run``); every other command line, and
``campaign`` without ``--scheduler``, goes to the Rust program.
"""

import argparse
import sys
from typing import List

from ._cfsr import cli_main


def _wants_dask(argv: List[str]) -> bool:
    """True for ``campaign ... --scheduler ADDRESS``: the campaign goes to a Dask cluster."""
    return argv[:1] == ["campaign"] and any(a == "--scheduler" or a.startswith("--scheduler=") for a in argv[1:])


def _positive(text: str) -> int:
    """A whole number of at least 1 (an argparse type: a usage error otherwise)."""
    try:
        value = int(text)
    except ValueError:
        raise argparse.ArgumentTypeError(f"expected a whole number of at least 1, got {text!r}") from None
    if value < 1:
        raise argparse.ArgumentTypeError(f"expected a whole number of at least 1, got {value}")
    return value


def _campaign_on_dask(argv: List[str]) -> int:
    """``cfsr campaign FILE --scheduler ADDRESS``: runs the campaign on the Dask cluster at
    ADDRESS, writes ``--out`` like the local executor and prints one line of results. Exit
    status 0, 1 for an invalid campaign or a failed cluster, 2 for a usage error."""
    parser = argparse.ArgumentParser(
        prog="cfsr campaign",
        description="Run a Monte Carlo campaign on a Dask cluster (chunks of runs as tasks).",
    )
    parser.add_argument("file", help="campaign file (TOML)")
    parser.add_argument("--scheduler", required=True, help="Dask scheduler address, e.g. tcp://head:8786")
    parser.add_argument("--out", help="directory for runs.parquet, summary.json and report.html")
    parser.add_argument("--chunk", type=_positive, help="runs per Dask task (default: cfsr.campaign.default_chunk)")
    args = parser.parse_args(argv)
    try:
        from dask.distributed import Client

        from . import campaign
    except ImportError as e:
        print(f"error: --scheduler needs the campaign extra (pip install 'cfsr[campaign]'): {e}", file=sys.stderr)
        return 1
    try:
        plan = campaign.Campaign(args.file)
        with Client(args.scheduler) as client:
            rows = campaign.run(plan, client=client, out=args.out, chunk=args.chunk)
    except (ValueError, OSError) as e:
        print(f"error: {e}", file=sys.stderr)
        return 1
    ok = int((rows["status"] == "ok").sum())
    successes = int(rows["success"].sum())
    where = f" -> {args.out}" if args.out else ""
    print(f"{len(rows)} runs on {args.scheduler}: {ok} ok, {successes} successes{where}")
    return 0


def main() -> int:
    """Runs the command line with the arguments of ``sys.argv`` and returns its exit status."""
    sys.stdout.flush()
    sys.stderr.flush()
    try:
        if _wants_dask(sys.argv[1:]):
            return _campaign_on_dask(sys.argv[2:])
        return cli_main(["cfsr", *sys.argv[1:]])
    except KeyboardInterrupt:
        return 130


if __name__ == "__main__":
    sys.exit(main())

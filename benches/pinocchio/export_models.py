"""Export the benchmark models as Pinocchio binary archives for bench.cpp.

Each URDF is loaded on top of a free-flyer base with gravity set to zero
(space robot), exactly as the cfsr criterion benchmarks build them, and saved
with ``Model.saveToBinary`` so that the header-only C++ benchmark never links
the wheel's prebuilt URDF parser (see run.sh for why).

Usage: python export_models.py OUT_DIR NAME=URDF [NAME=URDF ...]
Writes OUT_DIR/<NAME>.bin for every model given and prints nq/nv.
"""

import sys
from pathlib import Path

import pinocchio as pin

def main() -> None:
    if len(sys.argv) < 3 or not all("=" in a for a in sys.argv[2:]):
        sys.exit(f"usage: {sys.argv[0]} OUT_DIR NAME=URDF [NAME=URDF ...]")
    out_dir = Path(sys.argv[1])
    out_dir.mkdir(parents=True, exist_ok=True)
    for name, urdf in (a.split("=", 1) for a in sys.argv[2:]):
        model = pin.buildModelFromUrdf(urdf, pin.JointModelFreeFlyer())
        model.gravity.setZero()
        model.saveToBinary(str(out_dir / f"{name}.bin"))
        print(f"exported {name}: nq={model.nq} nv={model.nv} njoints={model.njoints}")


if __name__ == "__main__":
    main()

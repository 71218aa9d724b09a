"""Export the benchmark models as Pinocchio binary archives for bench.cpp.

Each URDF is loaded on top of a free-flyer base with gravity set to zero
(space robot), exactly as the cfsr criterion benchmarks build them, and saved
with ``Model.saveToBinary`` so that the header-only C++ benchmark never links
the wheel's prebuilt URDF parser (see run.sh for why).

Usage: python export_models.py URDF_DIR OUT_DIR
Writes OUT_DIR/<name>.bin for every model in MODELS and prints nq/nv.
"""

import sys
from pathlib import Path

import pinocchio as pin

# Benchmark name -> URDF file name (relative to URDF_DIR).
MODELS = {
    "ur5": "ur5_robot.urdf",
    "panda": "panda.urdf",
}


def main() -> None:
    if len(sys.argv) != 3:
        sys.exit(f"usage: {sys.argv[0]} URDF_DIR OUT_DIR")
    urdf_dir, out_dir = Path(sys.argv[1]), Path(sys.argv[2])
    out_dir.mkdir(parents=True, exist_ok=True)
    for name, urdf in MODELS.items():
        model = pin.buildModelFromUrdf(str(urdf_dir / urdf), pin.JointModelFreeFlyer())
        model.gravity.setZero()
        model.saveToBinary(str(out_dir / f"{name}.bin"))
        print(f"exported {name}: nq={model.nq} nv={model.nv} njoints={model.njoints}")


if __name__ == "__main__":
    main()

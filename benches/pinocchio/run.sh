#!/usr/bin/env bash
# Build and run the Pinocchio C++ reference benchmark (bench.cpp).
#
# Usage: benches/pinocchio/run.sh        (from anywhere; paths are repo-relative)
# Needs: .venv with the `pin` wheel (Pinocchio, Eigen, Boost headers and libs
#        under site-packages/cmeel.prefix) and a C++17 compiler ($CXX, default g++).
# Writes: target/pinocchio-bench.json
#
# The benchmark is compiled header-only (no libpinocchio_*.so, no
# PINOCCHIO_ENABLE_TEMPLATE_INSTANTIATION) with -march=native. Linking the
# wheel's prebuilt URDF parser into such a build crashes (Eigen alignment
# mismatch between the two builds), so the URDF models are built in Python by
# export_models.py and handed over as binary archives; only
# libboost_serialization is linked.
set -euo pipefail

here="$(cd "$(dirname "${BASH_SOURCE[0]}")" && pwd)"
root="$(cd "$here/../.." && pwd)"
cd "$root"

die() {
  echo "run.sh: error: $*" >&2
  exit 1
}

python=".venv/bin/python"
[[ -x "$python" ]] || die "no Python venv at $root/.venv (create it and 'pip install pin example-robot-data')"
site="$("$python" -c 'import sysconfig; print(sysconfig.get_paths()["purelib"])')"
prefix="$site/cmeel.prefix"
[[ -f "$prefix/include/pinocchio/config.hpp" ]] \
  || die "Pinocchio headers not found under $prefix (install the 'pin' wheel into .venv)"
[[ -f "$prefix/include/eigen3/Eigen/Core" ]] || die "Eigen headers not found under $prefix/include/eigen3"
[[ -e "$prefix/lib/libboost_serialization.so" ]] || die "libboost_serialization.so not found under $prefix/lib"

cxx="${CXX:-g++}"
command -v "$cxx" > /dev/null || die "C++ compiler '$cxx' not found (set CXX)"

build="$here/build"
binary="$build/bench"
opt_flags=(-O3 -march=native -DNDEBUG)
# Boost.MPL/Fusion limits Pinocchio's headers require (from pinocchioTargets.cmake).
pinocchio_defs=(
  -DBOOST_MPL_LIMIT_LIST_SIZE=30
  -DBOOST_MPL_LIMIT_VECTOR_SIZE=30
  -DBOOST_MPL_CFG_NO_PREPROCESSED_HEADERS
  -DBOOST_FUSION_INVOKE_MAX_ARITY=12
)
# -Wno-stringop-overread: GCC 12 emits ~75 false positives (800 kB of output)
# for Eigen's AVX-512 stores in Pinocchio's composite-joint code.
compile=(
  "$cxx" -std=c++17 "${opt_flags[@]}" "-DBENCH_CXXFLAGS=\"${opt_flags[*]}\""
  "${pinocchio_defs[@]}" -Wno-stringop-overread
  -isystem "$prefix/include" -isystem "$prefix/include/eigen3"
  "$here/bench.cpp" -o "$binary.tmp"
  -L"$prefix/lib" -Wl,-rpath,"$prefix/lib" -lboost_serialization
)

mkdir -p "$build"
# Rebuild when the binary is missing or older than its source or this script
# (which holds the flags). One compile takes several minutes.
if [[ ! -x "$binary" || "$here/bench.cpp" -nt "$binary" || "$here/run.sh" -nt "$binary" ]]; then
  echo "compiling (takes a few minutes):"
  printf ' %q' "${compile[@]}"
  echo
  start=$SECONDS
  "${compile[@]}"
  mv "$binary.tmp" "$binary"
  echo "compiled in $((SECONDS - start)) s"
else
  echo "up to date: $binary"
fi

# The default servicer (cfsr_core::robots::default_servicer) as URDF, written by the cfsr
# command line (`cfsr export-urdf`; tests/urdf_loading.rs checks the round trip).
cargo run --release --locked --quiet --bin cfsr -- export-urdf > "$build/servicer.urdf"
"$python" "$here/export_models.py" "$build/models" ur5=tests/fixtures/urdf/ur5_robot.urdf \
  panda=tests/fixtures/urdf/panda.urdf servicer="$build/servicer.urdf"

mkdir -p target
"$binary" "$build/models" target/pinocchio-bench.json
echo "wrote target/pinocchio-bench.json"

#!/usr/bin/env bash
# cfsr-core onboard (docs/onboard.md): builds firmware/ for thumbv7em-none-eabihf, lists the
# panic paths still reachable (none allowed beyond tests/onboard/panic_paths_allowed.txt; with
# none left, the release build that links only without them, docs/onboard.md#no-panic-path), runs it
# on QEMU's mps2-an386 (Cortex-M4F) with -icount, runs the same calls on the host, and fails
# unless every number agrees within 1e-12 relative. Writes the figures (stack, memory, code
# size, instruction counts) to target/onboard/figures.md; with CFSR_WRITE_DOCS=1 also into
# docs/onboard.md. Installs what it needs (apt: qemu-system-arm, binutils-arm-none-eabi).
#
# Usage: tests/onboard/run.sh   (PYTHON: interpreter for compare.py, default python3)
set -euo pipefail
ROOT="$(cd "$(dirname "$0")/../.." && pwd)"
OUT="$ROOT/target/onboard"
PYTHON="${PYTHON:-python3}"
# A relative interpreter path (.venv/bin/python) names a file from the caller's directory.
case "$PYTHON" in /*) ;; */*) PYTHON="$PWD/$PYTHON" ;; esac
mkdir -p "$OUT"

if ! command -v qemu-system-arm >/dev/null || ! command -v arm-none-eabi-size >/dev/null; then
    SUDO=""; if [ "$(id -u)" -ne 0 ]; then SUDO="sudo"; fi
    $SUDO apt-get update -qq
    $SUDO env DEBIAN_FRONTEND=noninteractive apt-get install -y -qq --no-install-recommends \
        qemu-system-arm binutils-arm-none-eabi >/dev/null
fi
rustup target add thumbv7em-none-eabihf >/dev/null

cd "$ROOT/firmware"
# Not --locked: the build script depends on the facade, so a dependency added to the root
# manifest changes firmware/Cargo.lock too (as for fuzz/).
ELF="$ROOT/firmware/target/thumbv7em-none-eabihf/release/cfsr-firmware"
echo "-- build: host, then the firmware with its panics linked, to list the panic paths left"
cargo build --quiet --release
CARGO_TARGET_THUMBV7EM_NONE_EABIHF_RUSTFLAGS="--cfg cfsr_find_panics" \
    cargo build --quiet --release --target thumbv7em-none-eabihf
"$PYTHON" "$ROOT/tests/onboard/panic_paths.py" "$ELF" "$ROOT" >"$OUT/panic_paths.txt"
"$PYTHON" "$ROOT/tests/onboard/check_panics.py" "$OUT/panic_paths.txt" "$ROOT/tests/onboard/panic_paths_allowed.txt"
if [ ! -s "$OUT/panic_paths.txt" ]; then
    echo "-- build: the firmware (release, LTO, panic=abort) links only because no panic is reachable"
    if ! cargo build --quiet --release --target thumbv7em-none-eabihf; then
        # Its optimised code can differ from the panic-finding build's: link it with the symbol
        # defined, only to list its own panic paths, and fail.
        CARGO_TARGET_THUMBV7EM_NONE_EABIHF_RUSTFLAGS="-C link-arg=--defsym=cfsr_firmware_panic_path_is_linked=0" \
            cargo build --quiet --release --target thumbv7em-none-eabihf
        echo "panic paths of the release firmware:" >&2
        "$PYTHON" "$ROOT/tests/onboard/panic_paths.py" "$ELF" "$ROOT" >&2
        exit 1
    fi
fi

echo "-- run: host, then QEMU mps2-an386 with -icount shift=0 (one instruction per virtual ns)"
target/release/cfsr-firmware >"$OUT/host.txt"
status=0
timeout 300 qemu-system-arm -machine mps2-an386 -cpu cortex-m4 -nographic -monitor none -serial none \
    -semihosting-config enable=on,target=native -icount shift=0 -kernel "$ELF" >"$OUT/firmware.txt" || status=$?
if [ "$status" -ne 0 ]; then
    echo "firmware exited with status $status under QEMU; its output:" >&2
    tail -n 5 "$OUT/firmware.txt" >&2
    exit 1
fi

echo "-- compare and write the figures"
write_docs=()
if [ "${CFSR_WRITE_DOCS:-0}" = "1" ]; then write_docs=(--write-docs "$ROOT/docs/onboard.md"); fi
"$PYTHON" "$ROOT/tests/onboard/compare.py" --host "$OUT/host.txt" --firmware "$OUT/firmware.txt" \
    --elf "$ELF" --panic-paths "$OUT/panic_paths.txt" --qemu "$(qemu-system-arm --version | head -n 1)" --figures "$OUT/figures.md" \
    --docs "$ROOT/docs/onboard.md" "${write_docs[@]}"

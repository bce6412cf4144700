#!/usr/bin/env bash
# Build the Cortex-M4F firmware example and run it under QEMU (mps2-an386). Installs what
# it needs (Debian qemu-system-arm, binutils-arm-none-eabi; the Rust target). Exits non-zero
# if any per-tick output differs from the host's, or if a path's instructions per lookup rise
# more than 15 % above firmware/instruction-counts.toml (scripts/instruction_guard.py). Prints
# flash/RAM sizes.
set -euo pipefail
cd "$(dirname "$0")/.."

. scripts/lib-apt.sh
need_commands qemu-system-arm:qemu-system-arm arm-none-eabi-size:binutils-arm-none-eabi
rustup target add thumbv7em-none-eabihf >/dev/null

elf=target/thumbv7em-none-eabihf/release/lmc-firmware-example
(cd firmware && cargo build --release --quiet --target-dir ../target)
echo "== firmware under QEMU (mps2-an386, Cortex-M4F)"
(cd firmware && timeout 300 cargo run --release --quiet --target-dir ../target) | tee target/qemu-firmware.txt
python3 scripts/instruction_guard.py rust target/qemu-firmware.txt

echo "== sizes (arm-none-eabi-size -A, bytes)"
arm-none-eabi-size -A "$elf" | awk '$1 ~ /^\.(vector_table|text|rodata|data|bss|uninit)$/ {print "  " $1, $2}'
arm-none-eabi-nm --size-sort -S -C "$elf" | awk '
  function hex(s,   i, c, v) { v = 0; s = tolower(s); for (i = 1; i <= length(s); i++) { c = index("0123456789abcdef", substr(s, i, 1)) - 1; v = v * 16 + c }; return v }
  tolower($3) ~ /[tw]/ && /lmc_core/ { core += hex($2) }
  tolower($3) ~ /[tw]/ && /sqrt/ { libm += hex($2) }
  /TABLE_TMAX_NM|TABLE_ID_A/ { table += hex($2) }
  END { printf "  lmc-core code %d (+ libm sqrtf %d)\n  table data %d\n", core, libm, table }'

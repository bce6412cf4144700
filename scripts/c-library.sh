#!/usr/bin/env bash
# The C library (crates/lmc-c): build it for the host and for the Cortex-M4F, lint it, run the
# host C tests under ASan + UBSan (bad input at every function; the vendor-shaped shims), and
# run the C firmware example under QEMU, which fails on any output that differs from the Rust
# host's bit for bit. Prints instructions per lookup per path beside the Rust firmware's and
# the library's code size as linked. Installs what it needs (Debian gcc-arm-none-eabi,
# binutils-arm-none-eabi, qemu-system-arm; the Rust target).
#   scripts/c-library.sh            # everything
#   scripts/c-library.sh --bless    # rewrite crates/lmc-c/include/lmc.h (cbindgen 0.29.4)
set -euo pipefail
cd "$(dirname "$0")/.."

if [ "${1:-}" = "--bless" ]; then
  LMC_BLESS=1 cargo test --quiet --test c_header
  echo "rewrote crates/lmc-c/include/lmc.h"
  exit 0
fi

. scripts/lib-apt.sh
need_commands arm-none-eabi-gcc:gcc-arm-none-eabi arm-none-eabi-size:binutils-arm-none-eabi \
  qemu-system-arm:qemu-system-arm
rustup target add thumbv7em-none-eabihf >/dev/null

lib=crates/lmc-c
out=target/c-library
mkdir -p "$out"
echo "== lmc-c: fmt, clippy (host and thumbv7em-none-eabihf), build"
(cd $lib && cargo fmt -- --check)
(cd $lib && cargo clippy --quiet -- -D warnings)
(cd $lib && cargo clippy --quiet --target thumbv7em-none-eabihf -- -D warnings)
(cd $lib && cargo build --quiet --release)
(cd $lib && cargo build --quiet --release --target thumbv7em-none-eabihf)
host_a=$lib/target/release/liblmc_c.a
arm_a=$lib/target/thumbv7em-none-eabihf/release/liblmc_c.a

echo "== host C tests (gcc -fsanitize=address,undefined)"
H=$lib/tests/host
S=$lib/shims
CF=(-std=c11 -O1 -g -Wall -Wextra -Werror -fsanitize=address,undefined -fno-sanitize-recover=undefined
    -I$lib/include -Ifirmware-c -I$H -I$S/stubs -I$S/st-mcsdk -I$S/ti)
gcc "${CF[@]}" -DLMC_ARRAYS_CONSTANT -c $H/arrays.c -o $out/arrays_constant.o
gcc "${CF[@]}" -c $H/arrays.c -o $out/arrays_flux.o
gcc "${CF[@]}" $H/host_test.c $out/arrays_constant.o $out/arrays_flux.o $host_a -lm -lpthread -ldl -o $out/host_test
gcc "${CF[@]}" $H/shim_test.c $S/st-mcsdk/lmc_mcsdk.c $S/ti/lmc_ti.c $host_a -lm -lpthread -ldl -o $out/shim_test
$out/host_test
$out/shim_test

echo "== C firmware example under QEMU (mps2-an386, Cortex-M4F; arm-none-eabi-gcc, hard float)"
ACF=(-mcpu=cortex-m4 -mthumb -mfloat-abi=hard -mfpu=fpv4-sp-d16 -O2 -std=c11 -Wall -Wextra -Werror
     -ffreestanding -ffunction-sections -fdata-sections -I$lib/include -Ifirmware-c -I$S/stubs -I$S/st-mcsdk -I$S/ti)
# The shims build for the target too.
arm-none-eabi-gcc "${ACF[@]}" -c $S/st-mcsdk/lmc_mcsdk.c -o $out/lmc_mcsdk.o
arm-none-eabi-gcc "${ACF[@]}" -c $S/ti/lmc_ti.c -o $out/lmc_ti.o
elf=$out/lmc-c-firmware.elf
arm-none-eabi-gcc "${ACF[@]}" -nostdlib -T firmware-c/link.ld -Wl,--gc-sections -Wl,--no-warn-rwx-segments \
  -Wl,-z,noexecstack -Wl,-Map=$out/lmc-c-firmware.map firmware-c/main.c firmware-c/startup.c firmware-c/semihost.c $arm_a -lgcc -o $elf
qemu=(qemu-system-arm -cpu cortex-m4 -machine mps2-an386 -nographic -semihosting-config enable=on,target=native -icount shift=0 -kernel)
timeout 300 "${qemu[@]}" $elf 2>&1 | tee $out/qemu-c.txt
python3 scripts/instruction_guard.py c $out/qemu-c.txt

echo "== the same for a -mfloat-abi=softfp project: the library built for thumbv7em-none-eabi, -C target-cpu=cortex-m4"
rustup target add thumbv7em-none-eabi >/dev/null
(cd $lib && RUSTFLAGS="-C target-cpu=cortex-m4" cargo build --quiet --release --target thumbv7em-none-eabi)
SCF=("${ACF[@]/-mfloat-abi=hard/-mfloat-abi=softfp}")
arm-none-eabi-gcc "${SCF[@]}" -nostdlib -T firmware-c/link.ld -Wl,--gc-sections -Wl,--no-warn-rwx-segments \
  -Wl,-z,noexecstack firmware-c/main.c firmware-c/startup.c firmware-c/semihost.c $lib/target/thumbv7em-none-eabi/release/liblmc_c.a -lgcc -o $out/lmc-c-firmware-softfp.elf
timeout 300 "${qemu[@]}" $out/lmc-c-firmware-softfp.elf 2>&1 | grep -E "mismatches" | sed 's/^/  softfp: /'

rust_elf=target/thumbv7em-none-eabihf/release/lmc-firmware-example
if [ -x "$rust_elf" ]; then
  timeout 300 "${qemu[@]}" "$rust_elf" >$out/qemu-rust.txt 2>&1
  echo "== instructions per lookup per path, median / max: C library against the Rust firmware (same vectors)"
  python3 - "$out/qemu-c.txt" "$out/qemu-rust.txt" <<'PY'
import sys
sys.path.insert(0, "scripts")
from instruction_guard import measured
c, r = (measured(open(p).read()) for p in sys.argv[1:3])
for table, paths in c.items():
    for p, (_, a, ax) in paths.items():
        _, b, bx = r[table][p]
        print(f"  {table[:24]:24} {p:16} C {a:5} / {ax:5}  Rust {b:5} / {bx:5}  median ratio {a / b:.3f}")
PY
fi

echo "== code size of the library as linked (arm-none-eabi, --gc-sections; bytes)"
python3 - "$out/lmc-c-firmware.map" <<'PY'
import re, sys
text = open(sys.argv[1]).read()
text = text[text.index("Linker script and memory map"):]  # not the discarded sections
# Input sections: " .text.name  0xADDR  0xSIZE  path(member)", the name alone on its line if long.
sizes = {"text": 0, "rodata": 0}
for m in re.finditer(r"^ \.(text|rodata)[^\s]*\s*\n?\s+0x[0-9a-f]+\s+0x([0-9a-f]+)\s+(\S+)", text, re.M):
    if "liblmc_c.a" in m.group(3):
        sizes[m.group(1)] += int(m.group(2), 16)
print(f"  liblmc_c.a code (.text) {sizes['text']}, constants (.rodata) {sizes['rodata']}")
PY
arm-none-eabi-size -A $elf | awk '$1 ~ /^\.(vectors|text|rodata|data|bss)$/ {print "  firmware " $1, $2}'
echo "c-library: all checks passed"

#!/usr/bin/env bash
# tablegen --report opened in a real browser: headless Chromium (Debian's `chromium`, installed
# here if missing) renders report.html; the screenshot must not be blank and the page must log
# nothing to the console. Usage: scripts/report-check.sh PYTHON (a Python with matplotlib).
set -euo pipefail
cd "$(dirname "$0")/.."
python="${1:-python3}"
. scripts/lib-apt.sh
need_commands chromium:chromium
out=target/report-check
rm -rf "$out"
cargo run --release --quiet --bin tablegen -- --out "$out" --check kkt --check scan --report --quiet >/dev/null
timeout 120 chromium --headless --no-sandbox --disable-gpu --hide-scrollbars --window-size=1400,2400 \
  --enable-logging=stderr --v=0 --screenshot="$out/screenshot.png" "file://$PWD/$out/report.html" \
  >"$out/chromium.out" 2>"$out/chromium.err"
if grep -q ':CONSOLE' "$out/chromium.err"; then
  echo "report.html logged to the browser console:"; grep ':CONSOLE' "$out/chromium.err"; exit 1
fi
"$python" - "$out/screenshot.png" <<'PY'
import sys
import matplotlib.image as mpimg
import numpy as np
img = mpimg.imread(sys.argv[1])[..., :3]
ink = float(np.mean(np.any(img < 0.95, axis=-1)))
colours = len(np.unique((img * 255).astype(np.uint8).reshape(-1, 3), axis=0))
print(f"report screenshot {img.shape[1]}x{img.shape[0]} px: {100 * ink:.1f} % of pixels not white, {colours} colours")
assert ink > 0.05 and colours > 100, "the rendered report looks blank"
PY

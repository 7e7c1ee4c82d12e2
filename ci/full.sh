#!/usr/bin/env bash
# The nightly full-suite gate (issue 20): run every full-suite scene
# against the committed golden data and declared findings
# (golden/findings.toml, pinned in golden/findings_pins.json) and keep the
# report, its JSON, its plots and the log in a dated folder:
#
#   ${FULL_SUITE_OUT:-target/full}/YYYY-MM-DDTHHMMSSZ/{report.md,report_plots/,report.json,log.txt}
#
# and a symlink `latest` to it. Exit code: that of `validate report
# --gate` (0: no FAIL, REGRESSION, ERROR or CHANGED — declared FINDINGs
# are allowed; 1: the gate failed; 2: bad input). About 30 minutes on 2
# cores (budget 60). `.ci/run` stays the quick gate (ci/gate.sh).
# Extra arguments go to `validate report` (e.g. --threads 8).
set -uo pipefail
cd "$(dirname "$0")/.."
base="${FULL_SUITE_OUT:-target/full}"
out="$base/$(date -u +%Y-%m-%dT%H%M%SZ)"
mkdir -p "$out"
cargo build --release || exit 1
start=$(date +%s)
./target/release/validate report --suite full --gate \
  --out "$out/report.md" --json "$out/report.json" "$@" 2> >(tee "$out/log.txt" >&2)
code=$?
echo "wall time: $(( $(date +%s) - start )) s" | tee -a "$out/log.txt"
ln -sfn "$(basename "$out")" "$base/latest"
if [ -f "$out/report.md" ]; then
  # The verdict line, and every check the gate does not allow.
  grep -m1 '^\*\*' "$out/report.md" || true
  grep -E '\| \*\*(FAIL|REGRESSION|ERROR|CHANGED)\*\* \|' "$out/report.md" || true
fi
if [ "$code" -ne 0 ]; then
  echo "full-suite gate: FAILED (exit $code); see $out/report.md"
else
  echo "full-suite gate: passed; see $out/report.md"
fi
exit "$code"

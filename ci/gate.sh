#!/usr/bin/env bash
# The CI regression gate: clippy clean (-D warnings), then run the quick suite against the committed golden
# data and declared findings, and fail on any FAIL, REGRESSION, ERROR or
# CHANGED (`validate report --gate` exits 1 then, 2 on bad input; declared
# FINDINGs are allowed). The report (markdown + SVG plots + JSON)
# is left in target/ci/ for inspection.
set -uo pipefail
cd "$(dirname "$0")/.."
mkdir -p target/ci
# Lint first (issue 24): clippy on every target, warnings are errors.
if ! cargo clippy --release --all-targets -- -D warnings; then
  echo "quality gate: FAILED (clippy warnings)"
  exit 1
fi
cargo run --release -- report --suite quick --gate --out target/ci/report.md --json target/ci/report.json
code=$?
if [ -f target/ci/report.md ]; then
  # The verdict line, and every check that did not pass.
  grep -m1 '^\*\*' target/ci/report.md || true
  grep -E '\| \*\*(FAIL|REGRESSION|ERROR|CHANGED)\*\* \|' target/ci/report.md || true
fi
if [ "$code" -ne 0 ]; then
  echo "quality gate: FAILED (exit $code); see target/ci/report.md"
else
  echo "quality gate: passed"
fi
exit "$code"

#!/usr/bin/env bash
# The CI regression gate: run the quick suite and fail on any FAIL,
# REGRESSION or ERROR (validate report --gate exits 1 then).
set -euo pipefail
cd "$(dirname "$0")/.."
mkdir -p target/ci
cargo run --release -- report --suite quick --gate --out target/ci/report.md --json target/ci/report.json

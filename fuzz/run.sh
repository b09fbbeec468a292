#!/usr/bin/env bash
# Fuzzes the scene reader (parse → lower and validate → build the body) for a bounded time, not run by CI:
#
#     bash fuzz/run.sh [SECONDS]        # default 1800 (30 minutes)
#
# Needs the nightly toolchain and cargo-fuzz (`rustup toolchain install nightly`, `cargo install cargo-fuzz`).
# Runs at the lowest CPU priority in one process. Seeds: fuzz/corpus/scene/ (committed); inputs libFuzzer finds
# go to fuzz/corpus-run/ and crashes to fuzz/artifacts/scene/ (both ignored by git). No sanitizer: the code the
# target reaches has no `unsafe` (it never assembles), and debug assertions (overflow checks) stay on.
set -euo pipefail
cd "$(dirname "$0")"
seconds="${1:-1800}"
mkdir -p corpus-run
exec nice -n 19 cargo +nightly fuzz run scene --sanitizer none corpus-run corpus/scene -- \
    -dict=scene.dict -max_total_time="$seconds" -max_len=4096 -timeout=10 -rss_limit_mb=2048 -print_final_stats=1

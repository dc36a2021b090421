#!/usr/bin/env sh
# Fuzz one target for a while: scripts/fuzz.sh TARGET SECONDS
# TARGET is one of scenario, tie, vary, table_csv. Needs a nightly toolchain and cargo-fuzz
# (`cargo install cargo-fuzz`). New inputs go to fuzz/corpus/TARGET; crashes to
# fuzz/artifacts/TARGET (add them to the corpus once fixed: the corpus is replayed by
# `cargo test`).
set -eu
target=${1:?usage: scripts/fuzz.sh TARGET SECONDS}
seconds=${2:-120}
cd "$(dirname "$0")/.."
if ! rustup toolchain list | grep -q '^nightly'; then
    echo "fuzz.sh: no nightly toolchain (rustup toolchain install nightly)" >&2
    exit 2
fi
if ! cargo +nightly fuzz --version >/dev/null 2>&1; then
    echo "fuzz.sh: cargo-fuzz is not installed (cargo install cargo-fuzz)" >&2
    exit 2
fi
# Safe Rust only (unsafe_code is forbidden), so no sanitizer; debug assertions catch overflows.
exec cargo +nightly fuzz run --sanitizer none --debug-assertions "$target" -- \
    -max_total_time="$seconds" -max_len=4096 -timeout=10

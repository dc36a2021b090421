#!/usr/bin/env bash
# The one test command: the Rust test suite, then the Python package `moving_mass` built from
# this clone into a fresh virtual environment (target/py-venv) and its pytest tests, which
# compare it with the command line tool built by the first step.
#
# Needs cargo, and python3 ≥ 3.9 with the venv module; maturin, pytest and numpy come from PyPI.
# The page of `moving-mass serve` is tested in Debian's headless Chromium (/usr/bin/chromium,
# or $CHROMIUM) with Node.js and playwright-core from npm; without them that step is skipped
# with a notice (in CI, CI=true, it fails instead: .ci/run installs them).
set -euo pipefail
cd "$(dirname "$0")/.."

step() { printf '== %s\n' "$*"; }
fail() {
  printf 'scripts/test.sh: %s\n' "$*" >&2
  exit 1
}

step "cargo test --release --workspace"
cargo test --release --workspace

step "the command line tool the Python and browser tests compare against"
cargo build --release -p moving-mass-cli

step "browser end-to-end test of the moving-mass serve page (headless Chromium)"
e2e=crates/moving-mass-server/e2e
chromium=${CHROMIUM:-/usr/bin/chromium}
if command -v node >/dev/null && command -v npm >/dev/null && [ -x "$chromium" ]; then
  (cd "$e2e" && npm ci --no-audit --no-fund --loglevel=error) \
    || fail "npm ci in $e2e failed (playwright-core from the npm registry)"
  CHROMIUM="$chromium" node "$e2e/e2e.mjs" target/release/moving-mass
elif [ -n "${CI:-}" ]; then
  fail "node, npm and $chromium are needed for the browser test (.ci/run installs them)"
else
  echo "NOTICE: browser test skipped: it needs node, npm and $chromium (Debian: apt-get install -y chromium nodejs npm)"
fi

step "a sharded sweep on a real Slurm job array (scripts/test-slurm.sh)"
if command -v slurmctld >/dev/null && timeout 20 sinfo -h >/dev/null 2>&1; then
  scripts/test-slurm.sh
else
  echo "skipped: no Slurm cluster answers here (scripts/start-slurm.sh starts a one-node one, as root; .ci/run does)"
fi

command -v python3 >/dev/null || fail "python3 is not installed (Debian: apt-get install python3 python3-venv)"
python3 -c 'import sys; sys.exit(0 if sys.version_info >= (3, 9) else 1)' \
  || fail "Python >= 3.9 is needed (found $(python3 --version 2>&1))"

venv=target/py-venv
step "fresh virtual environment $venv"
rm -rf "$venv"
python3 -m venv "$venv" || fail "cannot create a virtual environment (Debian: apt-get install python3-venv)"
py="$venv/bin/python"
"$py" -m pip install --quiet --disable-pip-version-check maturin pytest numpy \
  || fail "cannot install maturin, pytest and numpy from PyPI"

step "pip install ./crates/moving-mass-py (the wheel, built by maturin)"
# A `maturin develop` leaves the module in the source tree; the wheel must hold a fresh build.
rm -f crates/moving-mass-py/python/moving_mass/*.so
start=$SECONDS
"$py" -m pip install --quiet --disable-pip-version-check ./crates/moving-mass-py \
  || fail "building or installing the Python package failed (see above)"
echo "wheel built and installed in $((SECONDS - start)) s"

step "pytest crates/moving-mass-py/tests"
cd crates/moving-mass-py/tests
"../../../$py" -m pytest -q -p no:cacheprovider .

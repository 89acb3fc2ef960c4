#!/usr/bin/env bash
# Installs what is missing, builds, and runs the whole test suite. Idempotent.
set -euo pipefail
here=$(cd "$(dirname "$0")/.." && pwd)
"$here/deploy/setup.sh"
build=${COBOT_BUILD_DIR:-$here/build}
cmake -S "$here" -B "$build" -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo >/dev/null
cmake --build "$build" --parallel "$(nproc)"
cd "$build"
# Each test runs once: the end-to-end tests' simulator waits for its robots (lockstep), so a
# loaded machine makes them slower, not different.
ctest --output-on-failure --parallel "$(nproc)" "$@"

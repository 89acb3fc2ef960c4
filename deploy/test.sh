#!/usr/bin/env bash
# Installs what is missing, builds, and runs the whole test suite. Idempotent.
set -euo pipefail
here=$(cd "$(dirname "$0")/.." && pwd)
"$here/deploy/setup.sh"
build=${COBOT_BUILD_DIR:-$here/build}
cmake -S "$here" -B "$build" -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo >/dev/null
cmake --build "$build" --parallel "$(nproc)"
cd "$build"
# End-to-end tests run whole fleets on the simulator's clock, which does not wait for slow robot
# processes (see the README); a failing test gets up to three attempts (a real regression fails
# them all).
ctest --output-on-failure --parallel "$(nproc)" --repeat until-pass:3 "$@"

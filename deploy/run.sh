#!/usr/bin/env bash
# The main job: installs what is missing, builds, and runs the fleet on this machine on a private
# DDS domain (loopback only): cobot-server, and cobotctl booking tasks against it and printing
# the resulting schedules. Idempotent; everything it writes goes under build/run/.
set -euo pipefail
here=$(cd "$(dirname "$0")/.." && pwd)
"$here/deploy/setup.sh"
build=${COBOT_BUILD_DIR:-$here/build}
cmake -S "$here" -B "$build" -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo >/dev/null
cmake --build "$build" --parallel "$(nproc)" --target cobot-server cobotctl

export COBOT_DOMAIN=${COBOT_DOMAIN:-42}
run="$build/run"
rm -rf "$run" && mkdir -p "$run"
bin="$build/bin"
ctl() { echo "\$ cobotctl $*"; "$bin/cobotctl" "$@" || true; }

users=(); [[ -f "$here/deploy/users.yaml" ]] && users=(--users "$here/deploy/users.yaml")
"$bin/cobot-server" --data-dir "$run/server" "${users[@]}" \
  --robot cobot1@elevator --robot cobot2@lobby --robot cobot3@kitchen >"$run/server.log" 2>&1 &
server=$!
trap 'kill $server 2>/dev/null; wait $server 2>/dev/null || true' EXIT

ctl ping --timeout 20
ctl places | head -12
ctl book GoToLocation --to "the meeting room" --owner "Adam" --email adam@example.org
ctl book DeliverObject --from kitchen --to 7412 --object coffee --owner "Manuela Veloso" --email manuela@example.org
ctl book DeliverMessage --to "Ana's office" --message "The seminar moved to 3 pm." --owner Brian --email brian@example.org
ctl book Telepresence --to 7415 --start +5m --end +20m --owner Joydeep --email joydeep@example.org
ctl book MultiObjectDeliver --stop pickup:7401:mail --stop dropoff:7420:mail --stop dropoff:7430:parcel --owner Tom --email tom@example.org
ctl book GoToLocation --to "Room 9999" --owner Adam
ctl schedule
ctl cancel 1 --as Eve
ctl cancel 1 --as Adam
ctl tasks
echo
echo "server log: $run/server.log; notices: $run/server/notices/"

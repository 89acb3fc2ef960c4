#!/usr/bin/env bash
# The main job: installs what is missing, builds, and runs the fleet on this machine on a private
# DDS domain (loopback only) with DDS Security on: a fleet CA and an identity per process made by
# deploy/cobot-keys, so every participant is authenticated, every topic access-controlled and
# every sample encrypted (COBOT_DDS_PROFILE=loopback runs it without). cobot-server on the
# simulator's clock, cobot-sim with three simulated robots (each a cobot-robot process it
# starts, as its own identity), the scripted scenario
# deploy/demo.yaml (bookings of every kind, a passer-by who interrupts a robot), a picture
# of the run and one of the robots' schedules. Then cobotctl shows what the server recorded. Everything goes under build/run/.
# The website (cobot-web, as identity "web") serves the run live on http://127.0.0.1:$COBOT_WEB_PORT/
# (8080 by default; any free port when that one is taken): its address is printed at the start.
# COBOT_KEEP=1 keeps the server and the website up after the scenario, until Ctrl-C.
# The scenario and cobotctl sign in as the demo account of deploy/users.yaml (an administrator,
# so the scenario books for its owners); its password file deploy/demo.password is a demo
# secret, public in this repository.
set -euo pipefail
here=$(cd "$(dirname "$0")/.." && pwd)
"$here/deploy/setup.sh"
build=${COBOT_BUILD_DIR:-$here/build}
cmake -S "$here" -B "$build" -G Ninja -DCMAKE_BUILD_TYPE=RelWithDebInfo >/dev/null
cmake --build "$build" --parallel "$(nproc)" --target cobot-server cobotctl cobot-sim cobot-robot cobot-web

export COBOT_DOMAIN=${COBOT_DOMAIN:-42}
export COBOT_DDS_PROFILE=${COBOT_DDS_PROFILE:-secure}
# cobot-sim and every cobotctl below sign in with these (their --user / --password-file).
export COBOT_USER="Demo Operator" COBOT_PASSWORD_FILE="$here/deploy/demo.password"
run="$build/run"
rm -rf "$run" && mkdir -p "$run"
bin="$build/bin"
robots=(--robot cobot1@lobby --robot cobot2@elevator --robot cobot3@7441)
# The fleet's keys: the server, the simulator, each robot, and an operator for cobotctl.
export COBOT_KEYS="$run/keys"
"$here/deploy/cobot-keys" "$COBOT_KEYS" --server server --sim sim --robot cobot1,cobot2,cobot3 --operator operator --web web \
  >"$run/keys.log"
ctl=("$bin/cobotctl" --identity operator)

"$bin/cobot-server" --data-dir "$run/server" --users "$here/deploy/users.yaml" --sim-clock "${robots[@]}" \
  >"$run/server.log" 2>&1 &
server=$!
web=
trap 'kill $server $web 2>/dev/null; wait $server $web 2>/dev/null || true' EXIT

# The website, on the fleet's bus as identity "web".
start_web() {
  "$bin/cobot-web" --identity web --port "$1" >"$run/web.log" 2>&1 &
  web=$!
  for _ in $(seq 100); do
    grep -q 'serving http' "$run/web.log" 2>/dev/null && return 0
    kill -0 "$web" 2>/dev/null || return 1
    sleep 0.1
  done
  return 1
}
start_web "${COBOT_WEB_PORT:-8080}" || start_web 0 || { echo "cobot-web did not start:"; cat "$run/web.log"; exit 1; }
url=$(grep -o 'http://127.0.0.1:[0-9]*/' "$run/web.log" | head -1)
port=${url##*:}; port=${port%/}
exec 3<>"/dev/tcp/127.0.0.1/$port" && printf 'GET / HTTP/1.0\r\n\r\n' >&3 && read -r answer <&3 && exec 3>&-
[[ $answer == *" 200 "* ]] || { echo "the website does not answer on $url: $answer"; exit 1; }
echo "== website: $url (sign in as Demo Operator, password in deploy/demo.password: a demo secret)"

# A picture of the schedules once the first four bookings are in, while the robots work on them.
(
  for _ in $(seq 900); do
    [ "$(grep -c 'booked task' "$run/server.log" 2>/dev/null)" -ge 4 ] && break
    sleep 0.1
  done
  "${ctl[@]}" schedule --svg "$run/schedule.svg" >"$run/schedule.txt" 2>&1 || true
  # The website shows the same live fleet (signed in as the demo account, through the bus).
  "$here/deploy/web-check.py" "$url" "$COBOT_USER" "$COBOT_PASSWORD_FILE" 3 >"$run/web-check.txt" 2>&1
  echo $? >"$run/web-check.rc"
) &
snapshot=$!

echo "== scenario deploy/demo.yaml: server + simulator + 3 robots at ${COBOT_SIM_RATE:-10}x real time, DDS profile $COBOT_DDS_PROFILE"
set +e
"$bin/cobot-sim" "${robots[@]}" --scenario "$here/deploy/demo.yaml" --spawn-robots "$bin/cobot-robot" \
  --rate "${COBOT_SIM_RATE:-10}" --picture "$run/demo.svg" 2>&1 | tee "$run/sim.log" | grep -vE '^\s*$' | grep -E "expect|PASS|FAIL|book|say|reply|robot says|scenario" || true
status=${PIPESTATUS[0]}
set -e

wait "$snapshot" || true

cat "$run/web-check.txt" 2>/dev/null || true
if [[ $(cat "$run/web-check.rc" 2>/dev/null) != 0 ]]; then
  echo "the website did not show the fleet (build/run/web-check.txt, build/run/web.log); the end of web.log:"
  tail -n 20 "$run/web.log" | sed 's/^/    /'
  status=1
fi

echo "== what the server recorded"
"${ctl[@]}" tasks || true
if command -v rsvg-convert >/dev/null; then
  rsvg-convert "$run/demo.svg" -o "$run/demo.png"
  if [ -f "$run/schedule.svg" ]; then rsvg-convert "$run/schedule.svg" -o "$run/schedule.png"; fi
fi
echo "pictures: $run/demo.svg (the run), $run/schedule.svg (the schedules early in the run)"
echo "logs: $run/server.log, $run/sim.log, $run/web.log; notices: $run/server/notices/"
if [[ -n ${COBOT_KEEP:-} ]]; then
  echo "== the server and the website stay up on $url: Ctrl-C ends them"
  wait "$server" || true
fi
exit "$status"

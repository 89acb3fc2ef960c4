#!/usr/bin/env bash
# Fresh-machine check: runs the README's commands on a minimal Debian 12, so that a package
# deploy/setup.sh forgets fails here instead of on a newcomer's machine.
#
# It keeps a pristine root under $COBOT_FRESH_CACHE (default /var/cache/cobot-fresh): debootstrap
# --variant=minbase bookworm, then only `g++ cmake make git ca-certificates`. The root is rebuilt
# when it is older than $COBOT_FRESH_MAX_AGE_DAYS (7) or when its recipe (suite, mirror, package
# list, the function build_root) changes. Each check runs in a throwaway overlay of
# that root: it clones the repository's HEAD commit into /root/cobot, then runs there, as root,
#   deploy/setup.sh                    (with the network, for apt)
#   deploy/run.sh                      (the main job)
#   deploy/test.sh                     (the whole suite; left out with --main-only)
# The last two run in a network namespace of their own (loopback only), so that their DDS
# domains never meet those of other fleets or test runs on this machine. Between runs the check
# keeps only Debian's downloaded .debs and a ccache, both under the cache folder; every mount
# is undone on exit, also when interrupted. Needs root; installs debootstrap on the host.
#
# Usage: deploy/fresh-check.sh [--main-only]
# Settings: COBOT_FRESH_CACHE, COBOT_FRESH_MAX_AGE_DAYS, COBOT_FRESH_MIRROR, COBOT_FRESH_STEP_TIMEOUT
# (60m, for each step), COBOT_FRESH_TMPFS_SIZE (10g, what one check may write).
set -euo pipefail
here=$(cd "$(dirname "$0")/.." && pwd)

with_tests=1
case "${1:-}" in
  "") ;;
  --main-only) with_tests=0 ;;
  *) echo "usage: $0 [--main-only]" >&2; exit 2 ;;
esac

SUITE=bookworm
MIRROR=${COBOT_FRESH_MIRROR:-http://deb.debian.org/debian}
BASE_PACKAGES=(g++ cmake make git ca-certificates)
cache=${COBOT_FRESH_CACHE:-/var/cache/cobot-fresh}
max_age_days=${COBOT_FRESH_MAX_AGE_DAYS:-7}
step_timeout=${COBOT_FRESH_STEP_TIMEOUT:-60m}

log() { echo "[$(date +%H:%M:%S)] fresh-check: $*"; }
die() { log "$*" >&2; exit 1; }

[ "$(id -u)" -eq 0 ] || die "needs root (debootstrap, chroot and mounts): sudo $0"

# What the check itself needs on the host.
host_missing=()
for tool in debootstrap:debootstrap ip:iproute2 unshare:util-linux git:git; do
  command -v "${tool%%:*}" >/dev/null || host_missing+=("${tool##*:}")
done
if ((${#host_missing[@]})); then
  log "installing on the host: ${host_missing[*]}"
  apt-get update -qq
  DEBIAN_FRONTEND=noninteractive apt-get install -y -qq --no-install-recommends "${host_missing[@]}"
fi

mkdir -p "$cache/apt-archives/partial" "$cache/ccache"
# One check at a time on a machine: they share the caches, the cores and the DDS ports.
exec 9>"$cache/lock"
if ! flock -n 9; then
  log "waiting for another fresh check to finish"
  flock 9
fi

# --- mounts -------------------------------------------------------------------------------------
# Every folder a root gets mounted on; cleanup() takes them all down again.
mounted=()

# mount_system DIR: what a program inside the root DIR expects of a running system. /dev/pts and
# /dev/shm are the root's own (Fast DDS keeps its shared memory segments in /dev/shm).
mount_system() {
  local r=$1
  mounted+=("$r")
  mount -t proc proc "$r/proc"
  mount -t sysfs -o ro sysfs "$r/sys"
  mount --bind /dev "$r/dev"
  mount --make-private "$r/dev"
  mount -t devpts -o newinstance,ptmxmode=0666,mode=620 devpts "$r/dev/pts"
  mount -t tmpfs -o mode=1777 shm "$r/dev/shm"
  mount --bind "$cache/apt-archives" "$r/var/cache/apt/archives"
  cp -L /etc/resolv.conf "$r/etc/resolv.conf"
  # An installed Debian 12 has /etc/hosts naming localhost (debootstrap writes none); programs
  # that connect to "localhost" -- Selenium to chromedriver -- need it.
  [ -s "$r/etc/hosts" ] || printf '127.0.0.1\tlocalhost\n::1\t\tlocalhost ip6-localhost ip6-loopback\n' >"$r/etc/hosts"
}

# mounts_under DIR: the mount points at or below DIR, the deepest last.
mounts_under() {
  findmnt -rn -o TARGET | awk -v d="$1" '$0 == d || index($0, d "/") == 1'
}

# unmount_all DIR: ends the processes running inside the root DIR (a server a killed job left
# behind would hold its mounts), then takes down every mount at or below DIR, the deepest first
# (lazily when something still holds one).
unmount_all() {
  local r=$1 m tries pids
  for tries in $(seq 50); do
    pids=$(find /proc -mindepth 2 -maxdepth 2 -name root \( -lname "$r" -o -lname "$r/*" \) 2>/dev/null |
      cut -d/ -f3 || true)
    [ -n "$pids" ] || break
    kill -9 $pids 2>/dev/null || true
    sleep 0.1
  done
  for m in $(mounts_under "$r" | tac); do
    umount "$m" 2>/dev/null || umount -l "$m" || true
  done
}

work=""
cleanup() {
  local status=$? r left=0
  trap - EXIT INT TERM HUP
  set +e  # clean up all that can be, whatever fails on the way
  for r in "${mounted[@]}"; do unmount_all "$r"; done
  for r in "${mounted[@]}"; do
    if [ -n "$(mounts_under "$r")" ]; then
      log "mounts left behind:" >&2; mounts_under "$r" >&2; left=1
    fi
  done
  # Never remove a folder that still has something mounted in it (the host's /dev).
  if ((left)); then
    status=1
  elif [ -n "$work" ]; then
    rmdir "$work"
  fi
  ((status == 0)) || log "stopped (exit $status); $( ((left)) && echo "MOUNTS LEFT" || echo "no mounts left")" >&2
  exit "$status"
}
trap cleanup EXIT
trap 'log "interrupted"; exit 130' INT
trap 'log "terminated"; exit 143' TERM HUP

# in_root DIR COMMAND...: runs COMMAND in the root DIR with a clean environment; with
# isolate=1, in a network namespace of its own that has only a loopback interface.
isolate=0
in_root() {
  local r=$1; shift
  local run=(chroot "$r" /usr/bin/env -i HOME=/root TERM="${TERM:-dumb}"
    PATH=/usr/local/sbin:/usr/local/bin:/usr/sbin:/usr/bin:/sbin:/bin
    DEBIAN_FRONTEND=noninteractive CCACHE_DIR=/var/cache/ccache "$@")
  if ((isolate)); then
    unshare --net bash -c 'ip link set lo up && exec "$@"' bash "${run[@]}" 9>&-
  else
    "${run[@]}" 9>&-
  fi
}

# --- the pristine root --------------------------------------------------------------------------
build_root() {
  local r=$1
  debootstrap --variant=minbase --cache-dir="$cache/apt-archives" "$SUITE" "$r" "$MIRROR"
  # The sources of a Debian 12 installation: the release, its updates and security updates.
  cat >"$r/etc/apt/sources.list" <<EOF
deb $MIRROR $SUITE main
deb $MIRROR $SUITE-updates main
deb http://deb.debian.org/debian-security $SUITE-security main
EOF
  mount_system "$r"
  in_root "$r" apt-get update -qq
  in_root "$r" apt-get install -y -qq --no-install-recommends "${BASE_PACKAGES[@]}"
  unmount_all "$r"
  rm -rf "$r/var/lib/apt/lists/"* "$r/etc/resolv.conf"
  : >"$r/etc/resolv.conf"
  mkdir -p "$r/var/cache/ccache"
}

key=$( { declare -f build_root; echo "$SUITE $MIRROR ${BASE_PACKAGES[*]}"; } \
  | sha256sum | cut -c1-16)
root=$cache/root-$key
if [ -f "$root.ready" ] && [ -z "$(find "$root.ready" -mtime "+$((max_age_days - 1))")" ]; then
  log "reusing the root $root (made $(date -r "$root.ready" '+%F %H:%M'))"
else
  log "making a minimal Debian 12 root: debootstrap --variant=minbase $SUITE, then ${BASE_PACKAGES[*]}"
  for old in "$cache"/root-*; do
    [ -e "$old" ] || continue
    unmount_all "${old%.ready}"
    rm -rf --one-file-system "$old"
  done
  # Downloads older than 30 days go (apt fetches them again when a check still needs them).
  find "$cache/apt-archives" -name '*.deb' -mtime +30 -delete
  build_root "$root.new"
  mv "$root.new" "$root"
  touch "$root.ready"
  log "root ready: $root ($(du -sh "$root" | cut -f1))"
fi

# --- the check ----------------------------------------------------------------------------------
# The check's writes (packages, build tree) go to a tmpfs: fast, and gone at once when unmounted.
work=$(mktemp -d "$cache/run.XXXXXX")
mounted+=("$work")
mount -t tmpfs -o "size=${COBOT_FRESH_TMPFS_SIZE:-10g},mode=0755" fresh "$work"
mkdir "$work/upper" "$work/work" "$work/root"
mount -t overlay overlay -o "lowerdir=$root,upperdir=$work/upper,workdir=$work/work" "$work/root"
mount_system "$work/root"
mount --bind "$cache/ccache" "$work/root/var/cache/ccache"

commit=$(git -C "$here" rev-parse HEAD)
[ -z "$(git -C "$here" status --porcelain --untracked-files=no)" ] ||
  log "note: uncommitted changes are not checked, only the commit $commit"
log "cloning $commit into /root/cobot"
git clone -q --no-hardlinks "$here" "$work/root/root/cobot"
git -C "$work/root/root/cobot" checkout -q "$commit"

# The failed run's logs outlive the throwaway root: the main job's build/run and the tests' logs.
keep_logs() {
  local kept=$cache/last-failure src=$work/root/root/cobot/build
  rm -rf "$kept" && mkdir -p "$kept"
  [ -d "$src/run" ] && cp -r "$src/run" "$kept/" 2>/dev/null
  [ -d "$src/Testing/Temporary" ] && cp -r "$src/Testing/Temporary" "$kept/tests" 2>/dev/null
  log "the failed run's logs: $kept"
}

# step NAME NETWORK COMMAND: runs the command line in the clone, inside the root. It runs in the
# background so that a signal reaches the traps at once, not when the step is over.
step() {
  local name=$1 command=$3 start=$SECONDS status=0
  isolate=0; [ "$2" = net ] || isolate=1
  log "$name: $command"
  in_root "$work/root" timeout --kill-after=30s "$step_timeout" bash -c "cd /root/cobot && $command" &
  wait $! || status=$?
  if ((status != 0)); then
    keep_logs
    die "$name FAILED (exit $status) after $((SECONDS - start)) s: $command (in a fresh Debian 12 root)"
  fi
  log "$name passed in $((SECONDS - start)) s"
}

step set-up net deploy/setup.sh

step main-job loopback deploy/run.sh
clone=$work/root/root/cobot
for picture in demo.svg demo.png schedule.svg schedule.png; do
  [ -s "$clone/build/run/$picture" ] || die "the main job wrote no build/run/$picture"
done

if ((with_tests)); then
  step tests loopback deploy/test.sh
  # A test that skips for want of a program (python3 -m aiosmtpd, docker-compose) hides a
  # package missing from the set-up: on this root, no test may skip.
  skipped=$(cat "$clone/build/Testing/Temporary/LastTest"*.log | grep -E '^\[  SKIPPED \] [^ ]+\.' | sort -u || true)
  [ -z "$skipped" ] || die "tests skipped on the fresh root (is a package missing from deploy/setup.sh?):
$skipped"
fi
log "all passed on a fresh Debian 12 root in $SECONDS s"

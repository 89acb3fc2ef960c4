#!/usr/bin/env bash
# Installs the Debian 12 packages the project builds and runs with (only those missing).
# Idempotent: does nothing when everything is present. The list is complete for a minimal Debian 12
# (deploy/fresh-check.sh checks it): zlib1g-dev, for one, is there because CBC's link line asks for
# -lz and no CBC package depends on it.
set -euo pipefail
PACKAGES=(
  build-essential cmake ninja-build ccache pkg-config git
  libfastrtps-dev libfastcdr-dev fastddsgen fastdds-tools
  libeigen3-dev libompl-dev libboost-filesystem-dev libboost-system-dev libboost-serialization-dev
  libsuitesparse-dev libceres-dev coinor-libcbc-dev zlib1g-dev
  libsqlite3-dev sqlite3 libsodium-dev libgtest-dev libgmock-dev libbenchmark-dev
  libyaml-cpp-dev libcli11-dev libspdlog-dev nlohmann-json3-dev libcurl4-openssl-dev
  python3-aiosmtpd librsvg2-bin docker-compose openssl libcpp-httplib-dev
  chromium chromium-driver python3-selenium clang-format
)
missing=()
for p in "${PACKAGES[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if ((${#missing[@]})); then
  echo "setup: installing ${missing[*]}"
  SUDO=""; [[ $(id -u) -ne 0 ]] && SUDO=sudo
  $SUDO apt-get update -qq
  DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}"
else
  echo "setup: all packages present"
fi

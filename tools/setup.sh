#!/usr/bin/env bash
# Install gaitid's Debian dependencies (as root, or with sudo) and build it in ./build.
set -euo pipefail
cd "$(dirname "$0")/.."
PKGS="build-essential cmake libeigen3-dev libnlopt-dev libnlopt-cxx-dev libsundials-dev libyaml-cpp-dev
      libgtest-dev libgmock-dev libbenchmark-dev libcli11-dev libsimbody-dev zlib1g-dev
      libmujoco-dev libqhull-dev
      chromium"  # chromium: for tests only (cli.html opens report.html headless; skipped where absent)
missing=""
for p in $PKGS; do dpkg -s "$p" >/dev/null 2>&1 || missing="$missing $p"; done
if [ -n "$missing" ]; then
  SUDO=""; [ "$(id -u)" = 0 ] || SUDO="sudo"
  $SUDO apt-get update
  DEBIAN_FRONTEND=noninteractive $SUDO apt-get install -y --no-install-recommends $missing
fi
cmake -S . -B build -DCMAKE_BUILD_TYPE=Release
cmake --build build -j"$(nproc)"

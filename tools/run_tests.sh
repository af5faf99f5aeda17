#!/usr/bin/env bash
# Fresh Debian machine -> dependencies, build, and the whole test suite.
set -euo pipefail
cd "$(dirname "$0")/.."
bash tools/setup.sh
cd build && ctest --output-on-failure -j"$(nproc)"

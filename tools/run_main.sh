#!/usr/bin/env bash
# Fresh Debian machine -> dependencies, build, and the main job on the embedded default:
# fit contact parameters to the (synthetic) barefoot trial, AFO stiffness and alpha to the
# (synthetic) orthosis trial, and print both fitted-parameter reports. Results in ./out/.
set -euo pipefail
cd "$(dirname "$0")/.."
bash tools/setup.sh
./build/tools/cli/gaitid fit configs/barefoot.yaml --out out/barefoot "$@"
./build/tools/cli/gaitid fit configs/orthosis.yaml --out out/orthosis "$@"
./build/tools/cli/gaitid report out/orthosis/fit.yaml > /dev/null
echo "fit.yaml, report.txt and SVG plots are in out/barefoot and out/orthosis"

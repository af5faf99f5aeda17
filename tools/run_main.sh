#!/usr/bin/env bash
# Fresh Debian machine -> dependencies, build, and the main job on the embedded default:
# fit contact parameters to the (synthetic) barefoot trial, AFO stiffness and alpha to the
# (synthetic) orthosis trial, print both fitted-parameter reports, then diagnose the orthosis
# fit (residual, catalogue extensions, verdict). Results in ./out/.
set -euo pipefail
cd "$(dirname "$0")/.."
bash tools/setup.sh
./build/tools/cli/gaitid fit configs/barefoot.yaml --out out/barefoot "$@"
./build/tools/cli/gaitid fit configs/orthosis.yaml --out out/orthosis "$@"
./build/tools/cli/gaitid report out/orthosis/fit.yaml > /dev/null
# What the orthosis fit gets wrong, if anything: residual analysis and the catalogue's extensions.
./build/tools/cli/gaitid diagnose configs/diagnose_orthosis.yaml --out out/diagnosis --quiet "$@"
echo "fit.yaml, report.txt, report.html and SVG plots are in out/barefoot and out/orthosis; diagnosis.yaml, diagnosis.html and extended.yaml in out/diagnosis"

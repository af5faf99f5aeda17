#!/usr/bin/env bash
# The fast tests under AddressSanitizer + UndefinedBehaviorSanitizer (float-cast-overflow included:
# the undefined double -> int casts of issue 18), in their own build folder (build-asan, not the
# release build). Usage: tools/sanitize.sh [JOBS]   (default 2; run it under `nice` on a shared machine)
# GAITID_SANITIZE_TARGETS="gaitid test_config" limits the build (ctest then runs what was built).
# Exits non-zero on the first sanitizer report (-fno-sanitize-recover) or a failing test.
set -eu
SRC=$(cd "$(dirname "$0")/.." && pwd)
B="$SRC/build-asan"
J="${1:-2}"
FLAGS="-fsanitize=address,undefined -fsanitize=float-cast-overflow -fno-sanitize-recover=all -fno-omit-frame-pointer -g -O1"
cmake -S "$SRC" -B "$B" -DCMAKE_BUILD_TYPE=RelWithDebInfo -DCMAKE_CXX_COMPILER_LAUNCHER=ccache \
  -DCMAKE_CXX_FLAGS="$FLAGS" -DCMAKE_C_FLAGS="$FLAGS" \
  -DCMAKE_EXE_LINKER_FLAGS="-fsanitize=address,undefined" >/dev/null
# The fast test programs and the CLI (the shell catalogue runs it).
TARGETS="${GAITID_SANITIZE_TARGETS:-gaitid test_config test_io test_core}"
cmake --build "$B" -j "$J" --target $TARGETS
export ASAN_OPTIONS=detect_leaks=1:abort_on_error=1:strict_string_checks=1
export UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1
export GAITID_DATA_DIR="${GAITID_DATA_DIR:-$SRC/../shared/datasets}"
cd "$B"
ctest -R "^(Config|TrialConfig|BadInput|BallDrop|C3D|CompoundPendulum|Contact|DoublePendulum|DrivenSplit|Events|ForwardKinematics|FreeBlockFactorisation|Friction|GaitModel|GaitidCsv|InverseDynamics|MarkerEvents|MassMatrix|Mat5|Moore2015|OdeSystemCache|OdeSystemJacobian|OpenSim|PointJacobian|SimplePendulum|StructuredNewton|Table)\.|cli\.bad_inputs" \
  --output-on-failure -j "$J"

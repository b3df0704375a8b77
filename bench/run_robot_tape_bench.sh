#!/bin/sh
# Forward-kinematics tape cost per joint (issue 12): builds robot_tape_bench in a Release tree
# and prints, for the Puma 560 (DH YAML and URDF) and the Panda (URDF), the tape of position(q)
# with every joint a variable: instructions, ns per value and per reverse-mode gradient
# evaluation, and both per joint. Figures are in docs/benchmarks.md, "URDF robots".
# Usage: bench/run_robot_tape_bench.sh      (BUILD_DIR overrides the build tree, default build/bench)
set -eu
root=$(cd "$(dirname "$0")/.." && pwd)
build=${BUILD_DIR:-$root/build/bench}
cmake -S "$root" -B "$build" -G Ninja -DCMAKE_BUILD_TYPE=Release -DLC_BUILD_TESTS=OFF >/dev/null
ninja -C "$build" -j2 robot_tape_bench >/dev/null
exec "$build/bench/robot_tape_bench" "$@"

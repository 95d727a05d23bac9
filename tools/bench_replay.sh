#!/usr/bin/env bash
# tools/bench_replay.sh - the replay speed benchmark (docs/replay.md, "Speed"): a simulated
# one-hour car-highway drive (36 000 samples, ~3 600 epochs) replayed through the core on the
# host-release build, best of 5, printed as x real time on CPU time (wall time is printed too;
# on a shared machine it includes waiting for a core). A printed figure, not a timed test.
set -euo pipefail
cd "$(dirname "$0")/.."
cmake --preset host-release >/dev/null
cmake --build --preset host-release -j2 >/dev/null
py=$(sed -n 's/^ONEAXIS_PYTHON:FILEPATH=//p' build/host-release/CMakeCache.txt) # the build's interpreter (CMake ONEAXIS_PYTHON)
cli=build/host-release/tools/oneaxis/oneaxis
log=build/host-release/bench-1h.log
"$cli" simulate --scenario car-highway --seconds 3600 --no-truth -o "$log"
for i in 1 2 3 4 5; do "$cli" replay "$log" --json --quiet; done | "$py" -c '
import json, sys
runs = [json.loads(l) for l in sys.stdin]
b = min(runs, key=lambda j: j["cpu_s"])
print("replay bench (host-release): %d samples, %d epochs, %.0f s of log in %.1f ms CPU (%.1f ms wall), "
      "best of %d: %.0fx real time (target 100000x)" % (b["samples"], b["epochs"], b["log_s"], b["cpu_s"] * 1000,
      b["wall_s"] * 1000, len(runs), b["log_s"] / b["cpu_s"]))'

#!/usr/bin/python3
"""bench.quick: run `oneaxis bench --quick --json` and check that it printed every figure of
docs/performance.md, each a number with a unit and a method. No figure is compared to a
limit (printed benchmarks only; the footprint budget is qemu.footprint's check).

Usage: check_bench.py ONEAXIS WORKDIR
"""
import json
import math
import os
import subprocess
import sys

# Every key the table of docs/performance.md shows (parse.* keys come from the log's types).
REQUIRED = [
    "m3.sample_step.median", "m3.sample_step.max", "m3.sample_nav.median", "m3.sample_outputs.median",
    "m3.sample_outputs.max", "m3.sample_poax.median", "m3.sample_can.median", "m3.sample_can.max",
    "m3.epoch.median", "m3.epoch.max", "m3.epoch_line.median", "m3.parse.GGA.median",
    "m3.parse.RMC.median", "m3.parse.PGRMV.median", "m3.epoch_align.median", "m3.estimator.median",
    "m3.estimator.max", "m3.estimator.solves", "m3.instr_per_s.mean", "m3.instr_per_s.max",
    "m3.load_16mhz.mean", "m3.load_16mhz.max", "m3.load_120mhz.mean", "m3.load_120mhz.max",
    "m3.window_ls.median", "m3.window_ls.max", "m3.window_ls.solves",
    "fp.sizeof_app.m3", "fp.sizeof_app.m0", "fp.sizeof_app.host",
    "fp.image.flash", "fp.image.ram", "fp.core_linked.m3.flash", "fp.core_all.m3.flash", "fp.core_all.m0.flash",
    "fp.core_ram.m3", "fp.core_ram.m0", "fp.stack.worst", "fp.stack.measured", "fp.image.poll_cost_max",
    "host.replay.wall_s", "host.replay.x_realtime", "host.replay.cpu_s", "host.replay.x_realtime_wall", "host.callgrind.total_instr",
    "host.callgrind.poll_instr_per_sample",
    "nmea.gpsd.ours_MBps", "nmea.gpsd.gpsd_MBps", "nmea.gpsd.ratio", "nmea.gpsd.ours_inproc_MBps",
    "nmea.genivi.ours_MBps", "nmea.genivi.gpsd_MBps", "nmea.genivi.ratio",
]
STRATEGIES = ["window", "open-loop", "limit", "limit-nudge", "limit-relearn", "rls"]
for s in STRATEGIES:
    REQUIRED += ["fxd.%s.fixed_ns" % s, "fxd.%s.double_ns" % s, "fxd.%s.ratio" % s,
                 "fxd.%s.dev_speed" % s, "fxd.%s.dev_bias" % s, "fxd.%s.dev_distance" % s]
for s in ("window", "limit-relearn"):
    REQUIRED += ["fxd.3state.%s.dev_%s" % (s, k) for k in ("speed", "bias", "bias_rate", "distance")]
MACHINE = ["nproc", "cpu", "kernel", "gcc", "arm-none-eabi-gcc", "qemu", "valgrind", "gpsdecode"]


def main():
    oneaxis, work = sys.argv[1], sys.argv[2]
    os.makedirs(work, exist_ok=True)
    r = subprocess.run([oneaxis, "bench", "--quick", "--json"], capture_output=True, text=True, timeout=220)
    with open(os.path.join(work, "bench-quick.json"), "w") as f:
        f.write(r.stdout)
    if r.returncode != 0:
        print(r.stdout[-3000:], r.stderr[-3000:])
        print("bench.quick: FAIL: oneaxis bench --quick --json exited %d" % r.returncode)
        return 1
    result = json.loads(r.stdout)
    figures = {f["key"]: f for f in result["figures"]}
    problems = []
    # the board image may build the thesis' LS strategies out (OA_WITH_LS_STRATEGIES 0): then the
    # bench says so with zero solves and has no solve cost to print
    built_out = figures.get("m3.window_ls.solves", {}).get("value") == 0 and \
        "OA_WITH_LS_STRATEGIES 0" in figures.get("m3.window_ls.solves", {}).get("method", "")
    for key in REQUIRED:
        f = figures.get(key)
        if f is None and built_out and key in ("m3.window_ls.median", "m3.window_ls.max"):
            continue
        if f is None:
            problems.append("%s: not printed" % key)
            continue
        v = f["value"]
        if not isinstance(v, (int, float)) or isinstance(v, bool) or not math.isfinite(v):
            problems.append("%s: value %r is not a finite number" % (key, v))
        if not f.get("unit") or not f.get("method"):
            problems.append("%s: no unit or no method" % key)
    for key in MACHINE:
        if not result.get("machine", {}).get(key):
            problems.append("machine.%s: missing" % key)
    for f in result["figures"]:
        print("bench: %-40s %14s %-12s %s" % (f["key"], f["value"], f["unit"],
                                             "" if f["met"] is None else ("target %s met" % f["target"] if f["met"]
                                                                          else "target %s missed" % f["target"])))
    print("bench: quick run took %s s" % result.get("seconds"))
    for p in problems:
        print("bench.quick: FAIL: " + p)
    print("bench.quick: %s (%d figures, %d required)" % ("FAIL" if problems else "PASS", len(figures), len(REQUIRED)))
    return 1 if problems else 0


if __name__ == "__main__":
    sys.exit(main())

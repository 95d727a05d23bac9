#!/usr/bin/python3
"""Checks of `oneaxis score` on the real drives of the shared data (docs/real-drives.md).

json:        the scorecard runs on both drives (its wall time printed as a benchmark); its JSON has every key of issue 13
             with a finite value; the text form prints the target lines; --out writes a plot
             per drive.
robustness:  issue 13 item 4's assert (robustness, not accuracy): in every outage of every
             drive entry, no car speed below -0.5 m/s and no speed error beyond 3 sigma of the
             core's own sigma. Prints every outage that breaks it.
The json check leaves the default scorecard in WORK/score.json and its text form (the target
lines) in WORK/score.txt: score.limits holds them to tests/score/limits.json without a second run.
"""
import argparse
import json
import math
import os
import subprocess
import sys
import time

OUTAGE_KEYS = ["from_s", "to_s", "v_err_max_mps", "pos_err_max_m", "floor_v_err_max_mps",
               "baseline_v_err_max_mps", "within_2sigma", "min_speed_mps", "within_1sigma", "err_over_sigma_max"]
SUMMARY_KEYS = ["worst_mps", "median_mps", "p90_mps", "floor_median_mps", "baseline_median_mps", "min_speed_mps",
                "within_1sigma", "within_2sigma"]
SETS = ["natural", "10s", "20s", "30s"]


def fail(msg):
    sys.exit("FAIL: " + msg)


def score(a, *args):
    t0 = time.monotonic()
    p = subprocess.run([a.cli, "score", "--data", a.data, *args], capture_output=True, text=True)
    if p.returncode != 0:
        fail(f"oneaxis score {' '.join(args)}: exit {p.returncode}\n{p.stderr}")
    return p.stdout, time.monotonic() - t0


def finite(v):
    return isinstance(v, (int, float)) and not isinstance(v, bool) and math.isfinite(v)


def save(a, name, text):
    path = os.path.join(a.work, name)
    with open(path + ".tmp", "w") as f:
        f.write(text)
    os.replace(path + ".tmp", path)


def check_json(a):
    for name in ("score.json", "score.txt"):  # a failed run leaves none for score.limits
        if os.path.exists(os.path.join(a.work, name)):
            os.remove(os.path.join(a.work, name))
    out, wall = score(a, "--json")
    j = json.loads(out)
    entries = [(d["name"], d["gyro"]) for d in j["drives"]]
    want = [("comma2k19-rav4", False), ("comma2k19-rav4", True), ("rtklib-car", False), ("rtklib-car", True)]
    if entries != want:
        fail(f"drive entries {entries}, want {want}")
    for d in j["drives"]:
        tag = f"{d['name']} gyro={d['gyro']}"
        if not d["outages"] or not any(o["set"] == "natural" for o in d["outages"]):
            fail(f"{tag}: no natural stretch among {len(d['outages'])} outages")
        for o in d["outages"]:
            if o["set"] not in SETS:
                fail(f"{tag}: set {o['set']}")
            bad = [k for k in OUTAGE_KEYS if not finite(o.get(k))]
            if bad:
                fail(f"{tag}: outage {o}: not finite: {bad}")
            if not o["from_s"] < o["to_s"] or not 0 <= o["within_1sigma"] <= o["within_2sigma"] <= 1:
                fail(f"{tag}: outage {o}")
        for s in SETS:
            m = d["summary"][s]
            bad = [k for k in SUMMARY_KEYS if not finite(m.get(k))]
            if m["outages"] < 1 or bad:
                fail(f"{tag}: summary {s} {m}: not finite: {bad}")
            if not m["median_mps"] <= m["p90_mps"] <= m["worst_mps"]:
                fail(f"{tag}: summary {s} out of order {m}")
        print(f"{tag}: {len(d['outages'])} outages; natural worst {d['summary']['natural']['worst_mps']:.2f} median "
              f"{d['summary']['natural']['median_mps']:.2f} m/s (floor {d['summary']['natural']['floor_median_mps']:.2f}, "
              f"LS {d['summary']['natural']['baseline_median_mps']:.2f})")
    # A benchmark, not an assert (house rule: no timed asserts; the suite shares 2 cores and a
    # loaded run took 109 s): printed against issue 13's 60 s so a slowdown is seen, never failed.
    print(f"benchmark: score --json took {wall:.1f} s wall clock (issue 13's goal <= 60 s: "
          f"{'met' if wall <= 60.0 else 'not met on this run'}; measured around the subprocess, "
          f"on however loaded the machine is)")
    plots = os.path.join(a.work, "plots")
    text, wall = score(a, "--out", plots)
    save(a, "score.json", out)
    save(a, "score.txt", text)
    targets = [l for l in text.splitlines() if l.startswith("target name=")]
    print("\n".join(targets))
    if len(targets) != 9:
        fail(f"{len(targets)} target lines, want 9")
    for name in ("comma2k19-rav4", "rtklib-car"):
        png = os.path.join(plots, f"{name}-score.png")
        if not os.path.getsize(png) > 10000:
            fail(f"{png} missing or empty")
    print(f"score --out: {wall:.1f} s wall, plots in {plots}")


def check_robustness(a):
    # the vehicle filter: the estimator this assert is for (issue 13)
    j = json.loads(score(a, "--json", "--vehicle", "car")[0])
    broken = 0
    for d in j["drives"]:
        for o in d["outages"]:
            why = []
            if o["min_speed_mps"] < -0.5:
                why.append(f"speed down to {o['min_speed_mps']:.2f} m/s")
            if o["err_over_sigma_max"] > 3.0:
                why.append(f"error {o['err_over_sigma_max']:.1f} sigma")
            if why:
                broken += 1
                print(f"{d['name']} gyro={d['gyro']} {o['set']} {o['from_s']:.1f}-{o['to_s']:.1f} s: "
                      f"{', '.join(why)} (max error {o['v_err_max_mps']:.2f} m/s)")
    total = sum(len(d["outages"]) for d in j["drives"])
    print(f"robustness: {broken} of {total} outages break it")
    if broken:
        fail(f"{broken} of {total} outages: a car speed below -0.5 m/s or an error beyond 3 sigma")


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--cli", required=True)
    ap.add_argument("--data", required=True)
    ap.add_argument("--work", required=True)
    ap.add_argument("check", choices=["json", "robustness"])
    a = ap.parse_args()
    os.makedirs(a.work, exist_ok=True)
    check_json(a) if a.check == "json" else check_robustness(a)


if __name__ == "__main__":
    main()

#!/usr/bin/python3
"""Issue 14 item 5: the simulator's UTC wraps at midnight and the RMC date advances.

  sim_midnight.py --oneaxis BIN --work DIR [--day]

1. `simulate --scenario car-highway --seconds 300 --start-utc 23:58:00`: every GGA/RMC time is a
   valid hhmmss (hh 00..23), one second after the one before modulo a day, the RMC date is
   140502 before midnight and 150502 after; the replay accepts every sentence (0 rejected, 0 UTC
   seconds held), applies as many epochs as the same drive at 03:20 and ends at the same
   distance (the solution does not depend on the clock of day).
2. `--day`: `simulate --seconds 86400` (the issue's repro, from 03:20): no time >= 240000, and
   its replay accepts every sentence, closes an epoch each second and ends within 100 m of
   the truth (before: 23 996 sentences rejected from 20.7 h on, final distance -503 km).
"""
import argparse
import csv
import json
import os
import re
import subprocess
import sys

TIME_RE = re.compile(r" N \$GP(GGA|RMC),(\d{6}),")


def run(cmd):
    p = subprocess.run(cmd, capture_output=True, text=True)
    if p.returncode != 0:
        sys.exit(f"FAIL: {' '.join(cmd)} exited {p.returncode}: {p.stderr.strip()}")
    return p


def check_times(path, expect_dates):
    """(sentences, dates seen in order); fails on an invalid or non-consecutive time."""
    prev = {"GGA": None, "RMC": None}
    dates = []
    n = 0
    with open(path) as f:
        for line in f:
            m = TIME_RE.search(line)
            if not m:
                continue
            kind, hhmmss = m.group(1), m.group(2)
            hh, mm, ss = int(hhmmss[:2]), int(hhmmss[2:4]), int(hhmmss[4:])
            if hh > 23 or mm > 59 or ss > 59:
                sys.exit(f"FAIL: {path}: invalid UTC {hhmmss} in {line.strip()}")
            sod = hh * 3600 + mm * 60 + ss
            if prev[kind] is not None and sod != (prev[kind] + 1) % 86400:
                sys.exit(f"FAIL: {path}: {kind} time {hhmmss} does not follow {prev[kind]} s of day")
            prev[kind] = sod
            n += 1
            if kind == "RMC":
                date = line.split(",")[9]
                if not dates or dates[-1] != date:
                    dates.append(date)
    if expect_dates is not None and dates != expect_dates:
        sys.exit(f"FAIL: {path}: RMC dates {dates}, expected {expect_dates}")
    return n, dates


def final(csv_path):
    with open(csv_path) as f:
        rows = list(csv.DictReader(f))
    return float(rows[-1]["distance_m"]), float(rows[-1]["truth_distance_m"])


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--oneaxis", required=True)
    ap.add_argument("--work", required=True)
    ap.add_argument("--day", action="store_true")
    a = ap.parse_args()
    os.makedirs(a.work, exist_ok=True)
    b = a.oneaxis
    res = {}
    for name, extra in (("midnight", ["--start-utc", "23:58:00"]), ("morning", [])):
        log = os.path.join(a.work, f"{name}.log")
        run([b, "simulate", "--scenario", "car-highway", "--seconds", "300", *extra, "-o", log])
        out = run([b, "replay", log, "--json", "--quiet", "--csv", os.path.join(a.work, f"{name}.csv")])
        res[name] = json.loads(out.stdout)
    n, _ = check_times(os.path.join(a.work, "midnight.log"), ["140502", "150502"])
    mid, morn = res["midnight"], res["morning"]
    core = mid["core"]
    print(f"midnight: {n} GGA/RMC times valid, dates 140502 -> 150502; epochs {core['epochs']} "
          f"(03:20 start: {morn['core']['epochs']}), sentences rejected {core['sentences_rejected']}, "
          f"UTC held {core['gps_time_refused']}")
    if core["sentences_rejected"] != 0 or core["gps_time_refused"] != 0 or core["gps_rejected"] != 0:
        sys.exit(f"FAIL: sentences refused across midnight: {core}")
    if core["epochs"] != morn["core"]["epochs"] or mid["epochs"] != morn["epochs"]:
        sys.exit("FAIL: a different number of epochs across midnight")
    d_mid, t_mid = final(os.path.join(a.work, "midnight.csv"))
    d_morn, _ = final(os.path.join(a.work, "morning.csv"))
    print(f"final distance {d_mid:.3f} m (truth {t_mid:.3f} m, 03:20 start {d_morn:.3f} m)")
    if d_mid != d_morn or abs(d_mid - t_mid) > 100.0:
        sys.exit("FAIL: the final distance across midnight is not the drive's")
    if a.day:
        log = os.path.join(a.work, "day.log")
        run([b, "simulate", "--scenario", "car-highway", "--seconds", "86400", "-o", log])
        n, dates = check_times(log, ["140502", "150502"])
        print(f"day: {n} GGA/RMC times valid over 86400 s, dates {dates}")
        day = json.loads(run([b, "replay", log, "--json", "--quiet"]).stdout)
        os.remove(log)
        core = day["core"]
        print(f"day replayed: {core['epochs']} epochs, sentences rejected {core['sentences_rejected']}, "
              f"UTC held {core['gps_time_refused']}, distance error max {day['pos_err_max_m']} m, "
              f"speed error max {day['v_err_max_mps']} m/s")
        if core["sentences_rejected"] != 0 or core["gps_time_refused"] != 0 or core["epochs"] < 86390:
            sys.exit(f"FAIL: the day-long drive lost epochs: {core}")
        if day["pos_err_max_m"] > 100.0:
            sys.exit("FAIL: the day-long drive's distance is off by more than 100 m")
    print("sim-midnight: passed")


if __name__ == "__main__":
    main()

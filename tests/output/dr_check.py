#!/usr/bin/python3
"""dr_check.py - the core's dead-reckoned position ($INGGA quality 6 + $INGST) read back by
the ecosystem's decoders: gpsd (gpsdecode -j) and pynmea2, and checked against the
simulated truth.

    dr_check.py --cli ONEAXIS --work DIR

Simulates car-highway with the gyro, the thesis' bias model (--bias-wander 0) and a 60 s GPS
outage at 310 s; replays it with the car profile (docs/estimation.md) and --dead-reckon, the
serial output to a file. Every $IN line must parse with pynmea2 (checksum checked) and be at
most 82 characters; gpsd must report each GGA as a TPV with status 5 (dead reckoning) and
mode 3, at the position pynmea2 reads (gpsd learns the cycle on the first GGA and
reports from the second on), and each GST with the same sigma. The truth position
of each sentence's time is the simulator's: the drive's origin and course (M origin) and the
truth distance of that sample (the replay's CSV). Checks are structural plus a gross-error
bound (5 sigma + 1 m); the figures are printed:

    dr-check gga=N gst=N gpsd_tpv_dr=N decoders_agree=N err_max_m=.. sigma_at_max_m=.. within_2sigma=..
"""
import argparse
import csv
import json
import math
import os
import subprocess
import sys

import pynmea2

CAR_PROFILE = ["--strategy", "rls", "--lambda", "0.97", "--process-noise", "0.085", "--sigma-noise", "0.085",
               "--jump-sigmas", "3", "--gyro", "--gyro-deadband", "0.075", "--close-on-velocity"]
SIM_START_S = 3 * 3600 + 20 * 60  # the simulator's fixes start at 03:20:00 UTC


def fail(msg):
    sys.exit(f"FAIL: {msg}")


def run(*args):
    p = subprocess.run(args, capture_output=True, text=True)
    if p.returncode != 0:
        fail(f"{' '.join(args)}: exit {p.returncode}\n{p.stderr}")
    return p.stdout


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--cli", required=True)
    ap.add_argument("--work", required=True)
    a = ap.parse_args()
    os.makedirs(a.work, exist_ok=True)
    log, nmea, csv_path = (os.path.join(a.work, n) for n in ("dr.log", "dr.nmea", "dr.csv"))
    run(a.cli, "simulate", "--scenario", "car-highway", "--gyro", "--bias-wander", "0", "--outage", "310:370",
        "-o", log)
    summary = json.loads(run(a.cli, "replay", log, *CAR_PROFILE, "--dead-reckon", "--json", "--quiet",
                             "--nmea-out", nmea, "--csv", csv_path))

    origin = None
    with open(log) as f:
        for line in f:
            p = line.split()
            if len(p) >= 6 and p[1] == "M" and p[2] == "origin":
                origin = (float(p[3]), float(p[4]), float(p[5]))
                break
    if origin is None:
        fail("no M origin in the simulated log")
    truth = {}
    with open(csv_path) as f:
        for row in csv.DictReader(f):
            truth[round(float(row["t_s"]) * 10)] = float(row["truth_distance_m"])

    raw = open(nmea, "rb").read().decode("ascii")
    lines = [l for l in raw.split("\r\n") if l.startswith("$IN")]
    if any(len(l) + 2 > 82 for l in lines):
        fail("a sentence longer than 82 characters")
    ggas, gsts = [], []
    for l in lines:
        msg = pynmea2.parse(l, check=True)
        if msg.sentence_type == "GGA":
            if int(msg.gps_qual) != 6:
                fail(f"GGA quality {msg.gps_qual}, not 6 (estimated): {l}")
            ggas.append(msg)
        elif msg.sentence_type == "GST":
            gsts.append(msg)
        else:
            fail(f"unexpected sentence {l}")
    if len(ggas) < 55 or len(ggas) != len(gsts):
        fail(f"{len(ggas)} GGA and {len(gsts)} GST for a 60 s outage (one each a second expected)")

    dec = subprocess.run(["gpsdecode", "-j"], input="\r\n".join(lines) + "\r\n", capture_output=True, text=True)
    if dec.returncode != 0:
        fail(f"gpsdecode: exit {dec.returncode}: {dec.stderr}")
    reports = [json.loads(l) for l in dec.stdout.splitlines() if l.startswith("{")]
    tpv = [r for r in reports if r.get("class") == "TPV" and r.get("status") == 5 and r.get("mode") == 3]
    gst_rep = [r for r in reports if r.get("class") == "GST"]
    # gpsd learns the cycle on the first GGA and reports from the second on (each when its
    # own cycle ends): one TPV fewer, paired with the GGAs from the second
    if len(tpv) != len(ggas) - 1 or len(gst_rep) != len(gsts):
        fail(f"gpsd reported {len(tpv)} dead-reckoning TPVs and {len(gst_rep)} GSTs for {len(ggas)} GGA")

    rad = math.pi / 180.0
    agree, within2, err_max, sigma_at_max = 0, 0, -1.0, 0.0
    for i, (g, s, sg) in enumerate(zip(ggas, gsts, gst_rep)):
        t = tpv[i - 1] if i >= 1 else {"lat": g.latitude, "lon": g.longitude}
        if abs(g.latitude - t["lat"]) > 1e-7 or abs(g.longitude - t["lon"]) > 1e-7:
            fail(f"pynmea2 {g.latitude},{g.longitude} and gpsd {t['lat']},{t['lon']} disagree")
        sigma = float(s.std_dev_latitude)
        if abs(sigma - sg["lat"]) > 1e-6:
            fail(f"GST sigma {sigma} read by gpsd as {sg['lat']}")
        agree += i >= 1
        ts = g.timestamp
        t_s = ts.hour * 3600 + ts.minute * 60 + ts.second + ts.microsecond / 1e6 - SIM_START_S
        d = truth.get(round(t_s * 10))
        if d is None:
            fail(f"no truth sample at {t_s} s")
        north, east = d * math.cos(origin[2] * rad), d * math.sin(origin[2] * rad)
        lat = origin[0] + north / 111132.0
        lon = origin[1] + east / (111320.0 * math.cos(origin[0] * rad))
        dn = (g.latitude - lat) * 111132.0
        de = (g.longitude - lon) * 111320.0 * math.cos(lat * rad)
        err = math.hypot(dn, de)
        if err > 5.0 * sigma + 1.0:
            fail(f"position {err:.1f} m off the truth at {t_s:.1f} s with a sigma of {sigma:.1f} m")
        within2 += err <= 2.0 * sigma
        if err > err_max:
            err_max, sigma_at_max = err, sigma
    print(f"dr-check gga={len(ggas)} gst={len(gsts)} gpsd_tpv_dr={len(tpv)} decoders_agree={agree} "
          f"err_max_m={err_max:.2f} sigma_at_max_m={sigma_at_max:.2f} within_2sigma={within2 / len(ggas):.3f} "
          f"(replay: outage_dr_pos_err_max_m={summary.get('outage_dr_pos_err_max_m')})")


if __name__ == "__main__":
    main()

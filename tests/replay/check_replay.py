#!/usr/bin/python3
"""End-to-end checks of the log format, simulator, importers and replays (docs/replay.md).

Each check is one ctest (replay.<name>). They run the real `oneaxis` binary and check its
output with independent tools: pynmea2 for every NMEA line, numpy for the comma2k19 arrays,
python-can's candump reader for the CAN log. Figures are printed; asserts are on structure,
on agreement between two computations, and on loose physical bounds.
"""
import argparse
import glob
import json
import math
import os
import shutil
import re
import subprocess
import sys

import numpy as np
import pynmea2

# the regression limits of the accuracy figures (tests/score/limits.json, issue 17 item 5)
sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "score"))
import check_limits  # noqa: E402
LIMITS = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "score", "limits.json")

ASF, VREF, ZERO_G = 3.92, 5.0, 2.5


def run(cli, *args, check=True):
    p = subprocess.run([cli, *args], capture_output=True, text=True)
    # exit 3: a replay that ran and wrote its outputs but has no figures (a short or noisy drive,
    # the 120 s ultralight), in one line; the checks here read its outputs and counters
    # (cli_conventions checks the status itself, with check=False)
    no_figures = p.returncode == 3 and args[:1] == ("replay",) and "no figures: " in p.stderr
    if check and p.returncode != 0 and not no_figures:
        sys.exit(f"FAIL: oneaxis {' '.join(args)} -> {p.returncode}\n{p.stderr}")
    return p


def read_log(path):
    """Records of a log as (t_us, type, rest)."""
    recs = []
    with open(path) as f:
        first = f.readline()
        assert first == "#oneaxis-log 1\n", first
        for line in f:
            if line.startswith("#"):
                continue
            line = line.rstrip("\n")
            t, typ, rest = line.split(" ", 2) if line.count(" ") >= 2 else (*line.split(" "), "")
            recs.append((int(t), typ, rest))
    return recs


def code_to_accel(code):
    return (code * VREF / 4096.0 - ZERO_G) * ASF


def expect(cond, msg):
    if not cond:
        sys.exit("FAIL: " + msg)


# ---------------------------------------------------------------- simulator
def simulate_deterministic(a):
    p1, p2, p3 = (os.path.join(a.work, f"det{i}.log") for i in range(3))
    run(a.cli, "simulate", "--scenario", "car-level", "--seed", "7", "-o", p1)
    run(a.cli, "simulate", "--scenario", "car-level", "--seed", "7", "-o", p2)
    run(a.cli, "simulate", "--scenario", "car-level", "--seed", "8", "-o", p3)
    b1, b2, b3 = (open(p, "rb").read() for p in (p1, p2, p3))
    expect(b1 == b2, "same seed gave different logs")
    expect(b1 != b3, "different seeds gave the same log")
    recs = read_log(p1)
    n_a = sum(1 for r in recs if r[1] == "A")
    expect(n_a == 860, f"car-level should have 86 s x 10 Hz = 860 samples, has {n_a}")
    short = os.path.join(a.work, "short.log")
    run(a.cli, "simulate", "--scenario", "ultralight", "--seconds", "20", "-o", short)
    n_a = sum(1 for r in read_log(short) if r[1] == "A")
    expect(n_a == 200, f"--seconds 20 gave {n_a} samples")
    # gyro records: fixed length, valid check byte, the tilt steps visible; A records unchanged
    g = os.path.join(a.work, "gyro.log")
    ng = os.path.join(a.work, "nogyro.log")
    run(a.cli, "simulate", "--scenario", "car-highway", "--gyro", "-o", g)
    run(a.cli, "simulate", "--scenario", "car-highway", "-o", ng)
    rg, rn = read_log(g), read_log(ng)
    expect([r for r in rg if r[1] != "G"] == rn, "--gyro changed the other records")
    G = [(t, bytes.fromhex(r.split()[1])) for t, typ, r in rg if typ == "G"]
    expect(len(G) == 4000 and all(len(b) == 4 and b[3] == b[0] ^ b[1] ^ b[2] for _, b in G), "bad G records")
    rate = {t: int.from_bytes(b[:2], "big", signed=True) / 100.0 for t, b in G}
    # the record before a sample holds the rate over the interval ending at it: the step to
    # 15 deg at 90 s is in the record of the 90.0 s sample (the first tilted one), not before
    expect(rate[90000000] > 100 and rate[170000000] < -100 and abs(rate[89900000]) < 0.2
           and abs(rate[50000000]) < 0.2, "tilt steps not in the gyro records of their samples")
    print(f"deterministic: seed 7 twice identical ({len(b1)} bytes), seed 8 differs; 860 and 200 samples")


def simulate_nmea(a):
    path = os.path.join(a.work, "nmea.log")
    run(a.cli, "simulate", "--scenario", "car-highway", "--outage", "100:130", "-o", path)
    recs = read_log(path)
    truth = [(t, float(r.split()[0])) for t, typ, r in recs if typ == "T"]
    tt = np.array([t for t, _ in truth]) / 1e6
    tv = np.array([v for _, v in truth])
    counts, errs, lens = {}, [], []
    outage_fix = 0
    for t, typ, line in recs:
        if typ != "N":
            continue
        msg = pynmea2.parse(line, check=True)  # raises on a bad checksum
        lens.append(len(line) + 2)
        counts[msg.sentence_type] = counts.get(msg.sentence_type, 0) + 1
        in_outage = 100e6 <= t < 130e6
        if msg.sentence_type == "GGA":
            expect((msg.gps_qual == 0) == in_outage, f"GGA at {t} us: quality {msg.gps_qual}, outage {in_outage}")
            outage_fix += in_outage
        if msg.sentence_type == "RMC":
            expect((msg.status == "V") == in_outage, f"RMC at {t} us: status {msg.status}")
        if getattr(msg, "manufacturer", "") == "GRM" and msg.data[0] == "V":  # PGRMV: east, north, up
            expect(not in_outage, f"PGRMV inside the outage at {t} us")
            e, n = float(msg.data[1]), float(msg.data[2])
            # the velocity in a sentence received at t is the truth about 2 s earlier
            fix_t = round((t / 1e6 + 0.05) - 2.0)
            ref = float(np.interp(fix_t, tt, tv))
            errs.append(math.hypot(e, n) - ref)
    errs = np.array(errs)
    print(f"sentences {counts}, line length {min(lens)}..{max(lens)} bytes incl. CR LF, "
          f"PGRMV speed - truth(t - 2 s): mean {errs.mean():+.3f} sd {errs.std():.3f} m/s, outage epochs {outage_fix}")
    expect(max(lens) <= 82, "an NMEA line is longer than 82 characters")
    expect(min(lens) > 20, "suspiciously short sentences")
    expect(abs(errs.mean()) < 0.02 and errs.std() < 0.08, "PGRMV speed does not match truth 2 s earlier")
    expect(outage_fix == 30, f"expected 30 no-fix epochs in 100:130, got {outage_fix}")


def simulate_physics(a):
    """ADC codes decode to truth accel + bias within the noise; bias shifts where the scenario says."""
    out = []
    for scen, seconds in (("car-level", 86), ("car-tilt", 86), ("car-highway", 400), ("ultralight", 120)):
        path = os.path.join(a.work, f"phys_{scen}.log")
        run(a.cli, "simulate", "--scenario", scen, "-o", path)
        recs = read_log(path)
        codes = np.array([int(r.split()[1]) for _, typ, r in recs if typ == "A"], dtype=float)
        T = np.array([[float(x) for x in r.split()] for _, typ, r in recs if typ == "T"])
        expect(len(codes) == len(T) == seconds * 10, f"{scen}: {len(codes)} samples, {len(T)} truth records")
        speed, dist, bias = T[:, 0], T[:, 1], T[:, 2]
        # truth distance is the integral of truth speed
        d_int = np.concatenate([[0], np.cumsum((speed[1:] + speed[:-1]) / 2 * 0.1)])
        expect(np.max(np.abs(d_int - dist)) < 0.05 + 1e-4 * dist.max(), f"{scen}: distance != integral of speed")
        # measured - bias, integrated over 0.1 s, is the change of speed (up to the tilt's cos)
        meas = code_to_accel(codes)
        dv = np.diff(speed)
        tilt = np.where(bias > 1.0, math.cos(math.radians(15)), 1.0)[:-1]
        resid = (meas[:-1] - bias[:-1]) * 0.1 - dv * tilt
        out.append(f"{scen}: bias {bias.min():+.3f}..{bias.max():+.3f}, accel residual mean "
                   f"{resid.mean() / 0.1:+.4f} sd {resid.std() / 0.1:.3f} m/s^2")
        expect(abs(resid.mean() / 0.1) < 0.03, f"{scen}: decoded acceleration biased")
        # in gear the bias wanders (Gauss-Markov, sigma 0.10 m/s^2, 15 s) about its level
        wander = bias[120:] - np.where(bias[120:] > 1.0, 2.538 + (0.20 if scen == "car-tilt" else -0.20),
                                       -0.20)
        if scen == "car-level":
            expect(np.all(np.abs(bias[:120] + 0.10) < 1e-9), "the bias in neutral is not -0.10")
            expect(abs(bias[120:].mean() + 0.20) < 0.12, "the bias in gear is not about -0.20")
        if scen == "car-tilt":
            expect(abs(bias[120:].mean() - 2.74) < 0.12, "tilt bias is not about 2.74 after the gear change")
        if scen == "car-highway":
            expect(bias[1000] > 2.0 and bias[1800] < 0.5 and bias[2500] > 2.0 and bias[3500] < 0.5, "tilt steps missing")
        if scen != "ultralight":
            expect(0.02 < wander.std() < 0.25, f"{scen}: bias wander sd {wander.std():.3f}")
            out[-1] += f", wander sd {wander.std():.3f}"
        if scen == "ultralight":
            slope = np.polyfit(np.arange(len(bias)) * 0.1, bias, 1)[0]
            out[-1] += f", slope {slope:+.4f} m/s^3"
            expect(abs(slope + 0.008) < 0.01 and abs(bias.mean() + 5.04) < 0.3, "ultralight bias model")
    print("\n".join(out))


# ---------------------------------------------------------------- importers
def import_comma2k19(a):
    seg = os.path.join(a.data, "comma2k19-rav4")
    path = os.path.join(a.work, "comma.log")
    run(a.cli, "import", "comma2k19", seg, "-o", path)
    recs = read_log(path)
    pl = os.path.join(seg, "processed_log")
    at = np.load(os.path.join(pl, "IMU/accelerometer/t"))
    av = np.load(os.path.join(pl, "IMU/accelerometer/value"))[:, 0]
    gt = np.load(os.path.join(pl, "GNSS/live_gnss_ublox/t"))
    gv = np.load(os.path.join(pl, "GNSS/live_gnss_ublox/value"))
    ct = np.load(os.path.join(pl, "CAN/speed/t"))
    t0 = min(at[0], gt[0])
    A = [(t, *map(int, r.split())) for t, typ, r in recs if typ == "A"]
    # each code is the 0.1 s bin mean of the forward axis, quantised by the 12-bit ADC
    worst = 0.0
    for t, idx, code in A:
        lo, hi = t / 1e6 - 0.1, t / 1e6
        sel = (at - t0 >= lo - 1e-9) & (at - t0 < hi - 1e-9)
        worst = max(worst, abs(code_to_accel(code) - av[sel].mean()))
    lsb = VREF / 4096 * ASF
    expect(worst <= lsb / 2 + 1e-9, f"decoded code differs from the bin mean by {worst:.4f} m/s^2")
    speeds = []
    for t, typ, line in recs:
        if typ == "N":
            msg = pynmea2.parse(line, check=True)
            if getattr(msg, "manufacturer", "") == "GRM" and msg.data[0] == "V":
                speeds.append((t, math.hypot(float(msg.data[1]), float(msg.data[2]))))
    # every PGRMV speed is a u-blox speed of that receive time
    for t, s in speeds:
        i = int(np.argmin(np.abs(gt - t0 - (t - 4000) / 1e6)))
        expect(abs(gv[i, 2] - s) < 0.011, f"PGRMV speed {s} vs u-blox {gv[i, 2]}")
    n_r = sum(1 for r in recs if r[1] == "R")
    expect(n_r == len(ct), f"{n_r} R records for {len(ct)} CAN speeds")
    expect(len(speeds) in (59, 60, 61), f"{len(speeds)} GPS epochs in a minute")
    print(f"comma2k19: {len(A)} samples (worst code vs bin mean {worst:.4f} m/s^2, LSB {lsb:.4f}), "
          f"{len(speeds)} GPS epochs, {n_r} CAN speeds")


def import_nmea_csv(a):
    nmea = os.path.join(a.data, "gpsd", "garmin15x.log")
    csv = os.path.join(a.work, "accel.csv")
    n_rows, rate = 60 * 50, 50.0
    with open(csv, "w") as f:
        f.write("time_s,accel_mps2\n")
        for i in range(n_rows):
            t = i / rate
            f.write(f"{t:.4f},{0.5 * math.sin(0.3 * t) - 0.2:.5f}\n")
    path = os.path.join(a.work, "nmea_csv.log")
    p = run(a.cli, "import", "nmea-csv", "--nmea", nmea, "--accel", csv, "-o", path)
    print(p.stderr.strip())
    recs = read_log(path)
    A = [int(r.split()[1]) for _, typ, r in recs if typ == "A"]
    expect(abs(len(A) - 599) <= 1, f"{len(A)} samples from 60 s of CSV")
    # bin means of the synthetic signal, decoded back
    for k in (0, 100, 400):
        ts = np.arange(k * 5, k * 5 + 5) / rate
        want = np.mean(0.5 * np.sin(0.3 * ts) - 0.2)
        expect(abs(code_to_accel(A[k]) - want) < 0.003, f"sample {k}: {code_to_accel(A[k])} vs {want}")
    N = [(t, line) for t, typ, line in recs if typ == "N"]
    src = [l.strip() for l in open(nmea, errors="replace") if l.startswith("$")]
    expect(len(N) > 50 and all(line in src for _, line in N), "N records are not the file's lines verbatim")
    ts = [t for t, _ in N]
    expect(ts == sorted(ts), "N records out of order")
    print(f"nmea-csv: {len(A)} samples, {len(N)} of {len(src)} sentences kept verbatim")
    # binary noise inside a line is kept as raw bytes (a U record), not dropped
    noisy = os.path.join(a.work, "noisy.nmea")
    raw = open(nmea, "rb").read().split(b"\n")
    k = next(i for i, l in enumerate(raw) if l.startswith(b"$PGRMV"))
    raw[k] = raw[k][:10] + b"\x01\xfe" + raw[k][10:]
    open(noisy, "wb").write(b"\n".join(raw))
    path2 = os.path.join(a.work, "noisy.log")
    run(a.cli, "import", "nmea-csv", "--nmea", noisy, "--accel", csv, "-o", path2)
    U = [bytes.fromhex(r) for _, typ, r in read_log(path2) if typ == "U"]
    expect(len(U) == 1 and U[0] == raw[k].rstrip(b"\r") + b"\r\n", f"noisy line not kept as raw bytes: {U}")
    # the core's line reader meets the noise and counts it; the other lines are used
    j = replay_json(a, path2)
    j0 = replay_json(a, path)
    expect(j["core"]["lines_rejected"] == 1 and j0["core"]["lines_rejected"] == 0, f"core counters {j['core']}")
    expect(j["core"]["epochs"] == j0["core"]["epochs"], "the noisy line cost an epoch")
    print(f"a line with binary noise became one U record of {len(U[0])} bytes; the core rejected and counted "
          f"that line only ({j['core']['epochs']} epochs either way)")


def doc_command(a, marker, out):
    """The documented import command of docs/log-format.md that contains marker, run with the
    data folder and output path of this test (so the doc's command is the tested one)."""
    doc = open(os.path.join(os.path.dirname(__file__), "..", "..", "docs", "log-format.md")).read()
    blocks = re.findall(r"```sh\n(.*?)```", doc, re.S)
    cmd = next(b for b in blocks if marker in b).replace("\\\n", " ").split()
    expect(cmd[:3] == ["oneaxis", "import", "nmea-csv"], f"not an import command: {cmd}")
    cmd = [c.replace("../shared/data", a.data) for c in cmd[1:]]
    cmd[cmd.index("-o") + 1] = out
    return cmd


def import_rtklib_car(a):
    d = os.path.join(a.data, "rtklib-car")
    path = os.path.join(a.work, "rtklib-car.log")
    cmd = doc_command(a, "rtklib-car/gnss.csv", path)
    p = run(a.cli, *cmd)
    print(p.stderr.strip())
    recs = read_log(path)
    imu = np.genfromtxt(os.path.join(d, "imu.csv"), delimiter=",", names=True)
    gnss = np.genfromtxt(os.path.join(d, "gnss.csv"), delimiter=",", names=True)
    t0 = imu["gpst_tod_s"][0]  # log time 0 (the offset cancels)
    meta = {r.split()[0]: r for _, typ, r in recs if typ == "M"}
    expect(meta["gps_latency_ms"] == "gps_latency_ms 400", f"latency record {meta.get('gps_latency_ms')}")
    A = {int(r.split()[0]): (t, int(r.split()[1])) for t, typ, r in recs if typ == "A"}
    G = {int(r.split()[0]): (t, r.split()[1]) for t, typ, r in recs if typ == "G"}
    expect(len(A) == len(G) and len(A) > 5400, f"{len(A)} samples, {len(G)} gyro records")
    worst_a = worst_g = 0.0
    for k in range(0, len(A), 97):
        lo, hi = t0 + k * 0.1, t0 + (k + 1) * 0.1
        m = (imu["gpst_tod_s"] >= lo - 1e-9) & (imu["gpst_tod_s"] < hi - 1e-9)
        expect(A[k][0] == round((k + 1) * 1e5) and G[k][0] == A[k][0], f"sample {k} stamped {A[k][0]}")
        worst_a = max(worst_a, abs(code_to_accel(A[k][1]) - np.mean(-imu["ax_g"][m]) * 9.80665))
        b = bytes.fromhex(G[k][1])
        expect(b[2] == 0 and b[3] == b[0] ^ b[1] ^ b[2], f"gyro record {G[k][1]}: status or XOR")
        rate = int.from_bytes(b[:2], "big", signed=True) / 100.0
        worst_g = max(worst_g, abs(rate - np.mean(imu["gy_dps"][m])))
    expect(worst_a <= 0.0025 and worst_g <= 0.0051, f"bin means: accel {worst_a:.4f} m/s^2, gyro {worst_g:.4f} deg/s")
    # R: one per solution row from the first IMU row on, the norm of vn, ve, vu
    R = [(t, float(r)) for t, typ, r in recs if typ == "R"]
    after = gnss["gpst_tod_s"] >= t0
    want = np.sqrt(gnss["vn_mps"] ** 2 + gnss["ve_mps"] ** 2 + gnss["vu_mps"] ** 2)[after]
    expect(len(R) == after.sum() and np.max(np.abs(np.array([v for _, v in R]) - want)) < 1e-4, "R records")
    # N: GGA, RMC, PGRMV at each whole UTC second, stamped at it + 0.4 s, valid checksums
    N = [(t, line) for t, typ, line in recs if typ == "N"]
    ggas = 0
    for t, line in N:
        msg = pynmea2.parse(line, check=True)
        if line.startswith("$GPGGA"):
            ggas += 1
            utc = msg.timestamp.hour * 3600 + msg.timestamp.minute * 60 + msg.timestamp.second
            expect(abs((utc + 18 - t0) + 0.4 - t / 1e6) < 1e-5, f"GGA {line} stamped {t} us")
        if line.startswith("$PGRMV"):
            gps_t = (t - 14000) / 1e6 - 0.4 + t0
            ve, vn = (float(x) for x in line.split(",")[1:3])
            for got, col in ((ve, "ve_mps"), (vn, "vn_mps")):
                expect(abs(got - np.interp(gps_t, gnss["gpst_tod_s"], gnss[col])) <= 0.0501, f"{line} at {gps_t}")
    expect(ggas > 540 and len(N) == 3 * ggas, f"{ggas} GGA, {len(N)} lines")
    # replays cleanly, with and without the gyro; the samples follow the reference's rate of change
    for opts in ((), ("--gyro",)):
        j = replay_json(a, path, *opts)
        c = j["core"]
        expect(c["lines_rejected"] == 0 and c["sentences_rejected"] == 0 and j["rejected_records"] == 0,
               f"rejections {c}")
        expect(c["epochs"] >= ggas - 1, f"{c['epochs']} epochs of {ggas}")
        show("rtklib-car" + (" --gyro" if opts else ""), j)
    ta = np.array([t for t, _ in A.values()]) / 1e6
    acc = np.array([code_to_accel(c) for _, c in A.values()])
    rt, rv = np.array([t for t, _ in R]) / 1e6, np.array([v for _, v in R])
    secs = np.arange(2.0, ta[-1] - 2.0)
    dv = np.diff(np.interp(secs, rt, rv))
    am = np.array([acc[(ta > s) & (ta <= s + 1)].mean() for s in secs[:-1]])
    corr = np.corrcoef(am, dv)[0, 1]
    print(f"rtklib-car: correlation of 1 s sample means with the reference's change {corr:.3f}, offset "
          f"{np.mean(am - dv):.3f} m/s^2")
    expect(corr > 0.8, f"correlation {corr:.3f}: wrong axis or sign?")
    # bad input: an error naming the file and the reason, nothing written as if it were fine
    bad = [c.replace("ax_g", "ax_G") for c in cmd]
    q = run(a.cli, *bad, check=False)
    expect(q.returncode == 1 and "imu.csv: no column 'ax_G' in the header (gpst_tod_s, ax_g" in q.stderr, q.stderr)
    back = os.path.join(a.work, "backwards.csv")
    with open(back, "w") as f:
        f.write("gpst_tod_s,ax_g,gy_dps\n70461.9,0.1,0\n70462.0,0.1,0\n70461.95,0.1,0\n")
    bad = [back if c.endswith("imu.csv") else c for c in cmd]
    q = run(a.cli, *bad, check=False)
    expect(q.returncode == 1 and "backwards.csv:4: time 70461.950000 does not increase" in q.stderr, q.stderr)
    bad = cmd[:cmd.index("-o")] + ["--gnss-cols", "lat_deg,lon_deg", "-o", path + ".bad"]
    q = run(a.cli, *bad, check=False)
    expect(q.returncode == 1 and "gnss.csv: --gnss-cols names 6 columns" in q.stderr, q.stderr)
    print("bad inputs: " + "; ".join(l for l in (run(a.cli, *bad, check=False).stderr.strip(),)))


def import_phone_csv(a):
    """The documented phone-style command, on files built around a real Garmin capture: the
    accelerometer in its y column, the gyro's -x in rad/s, an OBD speed in km/h, UTC times."""
    nmea = os.path.join(a.data, "gpsd", "garmin15x.log")
    rmc = [l for l in open(nmea, errors="replace") if l.startswith("$GPRMC")]
    hh, mm, ss = int(rmc[0][7:9]), int(rmc[0][9:11]), int(rmc[0][11:13])
    utc0 = hh * 3600 + mm * 60 + ss
    os.chdir(a.work)
    os.makedirs("phone", exist_ok=True)
    os.chdir("phone")
    open("phone.nmea", "w").write(open(nmea, errors="replace").read())
    n = 60 * 50
    with open("accel.csv", "w") as fa, open("gyro.csv", "w") as fg, open("obd.csv", "w") as fo:
        fa.write("utc_s;ax;ay;az\n")
        fg.write("utc_s;gx;gy;gz\n")
        fo.write("utc_s,speed_kmh\n")
        for i in range(n):
            t = utc0 + i / 50.0
            fa.write(f"{t:.3f};0.01;{0.4 * math.sin(0.2 * i / 50.0):.5f};9.81\n")
            fg.write(f"{t:.3f};{-0.01 * math.cos(0.2 * i / 50.0):.6f};0;0\n")
            if i % 10 == 0:
                fo.write(f"{t:.3f},{36.0 + i / 100.0:.2f}\n")
    cmd = doc_command(a, "phone.nmea", "phone.log")
    p = run(a.cli, *cmd)
    print(p.stderr.strip())
    recs = read_log("phone.log")
    A = [int(r.split()[1]) for _, typ, r in recs if typ == "A"]
    G = [r.split()[1] for _, typ, r in recs if typ == "G"]
    R = [float(r) for _, typ, r in recs if typ == "R"]
    expect(abs(len(A) - 599) <= 1 and len(G) == len(A), f"{len(A)} samples, {len(G)} gyro records")
    want = np.mean(0.4 * np.sin(0.2 * np.arange(500, 505) / 50.0))
    expect(abs(code_to_accel(A[100]) - want) < 0.003, f"sample 100: {code_to_accel(A[100])} vs {want}")
    rate = int.from_bytes(bytes.fromhex(G[100])[:2], "big", signed=True) / 100.0
    want = np.mean(0.01 * np.cos(0.2 * np.arange(500, 505) / 50.0)) * 180 / math.pi
    expect(abs(rate - want) <= 0.0051, f"gyro 100: {rate} vs {want} deg/s")
    expect(len(R) == n // 10 and abs(R[0] - 10.0) < 1e-4, f"{len(R)} reference speeds, first {R[0]}")
    meta = [r for _, typ, r in recs if typ == "M"]
    expect("gps_latency_ms 400" in meta, f"meta {meta}")
    N = [t for t, typ, _ in recs if typ == "N"]
    expect(len(N) > 50, f"{len(N)} NMEA lines")
    print(f"phone-style: {len(A)} samples, {len(G)} gyro records, {len(R)} reference speeds, {len(N)} NMEA lines")


def cli_errors(a):
    cases = [
        (("replay",), 2, "no log file given"),
        (("replay", "x.log", "--strategy", "fastest"), 2, "unknown strategy 'fastest'"),
        (("replay", "x.log", "--window", "0"), 2, "--window 0: below 1 s (1..60 s)"),
        (("replay", "x.log", "--window", "61"), 2, "--window 61: above 60 s (1..60 s)"),
        (("replay", "x.log", "--window", "5s"), 2, "--window 5s: not a number (1..60 s)"),
        (("replay", "x.log", "--limit", "0"), 2, "--limit 0: not above 0 m/s ((0, 100] m/s)"),
        (("replay", "x.log", "--grade", "steep"), 2, "--grade steep: unknown grade 'steep' (one of off|auto|up|alt)"),
        (("replay", "x.log", "--win", "5"), 2, "unknown option '--win'"),
        (("replay", "x.log", "--gyro-dead", "1"), 2, "unknown option '--gyro-dead' (--gyro-deadband? names are not "
         "abbreviated)"),
        (("replay", "x.log", "--outage", "30:10"), 2, "--outage 30:10: wants FROM:TO"),
        (("replay", "x.log", "--lambda", "0.4"), 2, "--lambda 0.4: not above 0.5 ((0.5, 1])"),
        (("replay", "x.log", "--process-noise", "0.1:-1"), 2, "--process-noise 0.1:-1: wants MPS2[:WALK]"),
        (("replay", "x.log", "--process-noise", "0.1x"), 2, "--process-noise 0.1x: wants MPS2[:WALK]"),
        (("replay", "x.log", "--gyro-deadband", "-1"), 2, "--gyro-deadband -1: below 0 deg/s (0..10 deg/s)"),
        (("simulate", "--scenario", "car-level", "--bias-wander", "0.1:x", "-o", "/dev/null"), 2,
         "--bias-wander wants SIGMA[:TAU]"),
        (("simulate", "--scenario", "car-level", "--bias-wander", "0.1:0.1", "-o", "/dev/null"), 2,
         "--bias-wander wants TAU seconds"),
        (("simulate", "--scenario", "car-level", "--asf-true", "9", "-o", "/dev/null"), 2, "--asf-true wants"),
        (("simulate", "--scenario", "car-level", "--gyro-noise", "-1", "-o", "/dev/null"), 2, "--gyro-noise wants"),
        (("replay", "x.log", "--bogus"), 2, "unknown option '--bogus'"),
        (("replay", "/nonexistent/drive.log"), 1, "/nonexistent/drive.log: No such file"),
        (("simulate", "--scenario", "submarine", "-o", "/dev/null"), 2, "unknown scenario 'submarine'"),
        (("simulate", "--scenario", "car-level"), 2, "-o FILE is required"),
        (("import", "comma2k19", "/nonexistent", "-o", "/dev/null"), 1, "/nonexistent/processed_log: No such file"),
        (("import", "nmea-csv", "--nmea", "/nonexistent.nmea", "--accel", "x.csv", "-o", "/dev/null"), 1,
         "/nonexistent.nmea: No such file"),
        (("import", "gpx", "-o", "x"), 2, "unknown importer 'gpx'"),
        (("tables", "--wat"), 2, "unknown option '--wat'"),
    ]
    for args, rc, text in cases:
        p = run(a.cli, *args, check=False)
        expect(p.returncode == rc, f"oneaxis {' '.join(args)}: exit {p.returncode}, want {rc}\n{p.stderr}")
        expect(text in p.stderr, f"oneaxis {' '.join(args)}: stderr lacks '{text}': {p.stderr!r}")
        expect(p.stdout == "", f"oneaxis {' '.join(args)}: printed to stdout: {p.stdout!r}")
        expect("usage:" in p.stderr, f"oneaxis {' '.join(args)}: no usage hint")
        expect(len([l for l in p.stderr.splitlines() if not l.startswith(("usage:", "       "))]) == 1,
               f"oneaxis {' '.join(args)}: more than one line of complaint: {p.stderr!r}")
        print(f"exit {rc}: oneaxis {' '.join(args)}: {p.stderr.splitlines()[0]}")


# ---------------------------------------------------------------- replays through the core
KEYS = ["samples", "epochs", "v_rss_mps", "pos_rss_m", "resets", "bias_mean", "bias_rms"]
TRUTH_KEYS = ["v_err_rms_mps", "v_err_max_mps", "pos_err_max_m"]
OUTAGE_KEYS = ["outage_v_err_max_mps", "outage_pos_err_max_m", "outage_v_err_rms_mps"]


def replay_json(a, path, *opts):
    p = run(a.cli, "replay", path, "--json", "--quiet", *opts)
    return json.loads(p.stdout)


def sim(a, name, scen, *opts):
    path = os.path.join(a.work, name)
    run(a.cli, "simulate", "--scenario", scen, *opts, "-o", path)
    return path


def show(label, j):
    keys = [k for k in KEYS + TRUTH_KEYS + OUTAGE_KEYS if k in j]
    print(label + ": " + ", ".join(f"{k} {j[k]}" for k in keys))


def car_highway(a):
    path = sim(a, "highway.log", "car-highway")
    j = replay_json(a, path)
    show("car-highway default", j)
    for k in KEYS + TRUTH_KEYS:
        expect(k in j, f"JSON lacks {k}")
    expect(j["samples"] == 4000, f"samples {j['samples']}")
    expect(380 <= j["epochs"] <= 400, f"epochs {j['epochs']}")
    # the tilt steps (2.5 m/s^2) cost every strategy transients of several m/s: what the default
    # reaches today is the regression limit (limits.json), no longer a loose 5 m/s
    ol = replay_json(a, path, "--strategy", "open-loop")
    show("car-highway open-loop", ol)
    ok = check_limits.check_value(LIMITS, "replay:car_highway_default_v_err_rms", j["v_err_rms_mps"])
    ok &= check_limits.check_value(LIMITS, "replay:car_highway_default_v_err_max", j["v_err_max_mps"])
    ok &= check_limits.check_value(LIMITS, "replay:car_highway_open_loop_v_err_rms", ol["v_err_rms_mps"])
    expect(ok, "car-highway: a speed error beyond its regression limit (tests/score/limits.json)")
    expect(j["v_err_rms_mps"] < ol["v_err_rms_mps"], "the default strategy does no better than open loop")
    table = run(a.cli, "replay", path, "--quiet").stdout
    expect("velocity RSS vs GPS" in table and "speed error" in table, "summary table incomplete")


def strategies(a):
    path = sim(a, "strat.log", "car-level")
    for s in ["window", "open-loop", "limit", "limit-nudge", "limit-relearn", "rls"]:
        j = replay_json(a, path, "--strategy", s)
        show(s, j)
        expect(j["strategy"] == s and j["samples"] == 860, f"{s}: wrong run")
        expect(math.isfinite(j["v_rss_mps"]) and j["v_err_max_mps"] < 10, f"{s}: diverged")


def outage(a):
    path = sim(a, "outage.log", "car-highway")
    j0 = replay_json(a, path)
    j = replay_json(a, path, "--outage", "320:360")
    show("no outage", j0)
    show("--outage 320:360", j)
    for k in OUTAGE_KEYS:
        expect(k in j, f"JSON lacks {k}")
    expect(j["nmea_dropped"] >= 115, f"only {j['nmea_dropped']} lines dropped in 40 s")
    expect(j["epochs"] <= j0["epochs"] - 35, "the outage did not remove the epochs of 40 s")
    expect("outage_v_err_max_mps" not in j0, "outage figures without an outage")
    # an outage in the log itself (simulated receiver without fix) gives the same kind of figures
    path2 = sim(a, "outage2.log", "car-highway", "--outage", "320:360")
    j2 = replay_json(a, path2)
    show("simulated outage 320:360", j2)
    expect("outage_v_err_max_mps" in j2, "log outage not evaluated")


def bad_input(a):
    good = sim(a, "good.log", "car-level", "--seconds", "20")
    lines = open(good).read().splitlines(keepends=True)
    idx = next(i for i, l in enumerate(lines) if " A 50 " in l)
    cases = {
        "malformed": (lambda L: L[:idx] + ["5000000 A 50 notanumber\n"] + L[idx + 1:], "malformed A record", idx + 1),
        "unknown": (lambda L: L[:idx] + ["5000000 Z 1 2\n"] + L[idx:], "unknown record type 'Z'", idx + 1),
        "backwards": (lambda L: L[:idx] + ["100 A 999 2048\n"] + L[idx:], "time goes backwards", idx + 1),
        "truncated": (lambda L: L[:-1] + [L[-1].rstrip("\n")], "truncated last line", len(lines)),
    }
    for name, (mutate, problem, lineno) in cases.items():
        path = os.path.join(a.work, f"bad_{name}.log")
        with open(path, "w") as f:
            f.writelines(mutate(list(lines)))
        p = run(a.cli, "replay", path, "--quiet", check=False)
        expect(p.returncode == 1, f"{name}: exit {p.returncode}")
        expect(f"{path}:{lineno}: " in p.stderr and problem in p.stderr, f"{name}: stderr {p.stderr!r}")
        expect(p.stdout == "", f"{name}: a summary was printed for a partial replay")
        pj = run(a.cli, "replay", path, "--quiet", "--json", check=False)
        expect(pj.returncode == 1 and pj.stdout == "", f"{name}: --json printed a partial summary")
        j = replay_json(a, path, "--lenient")
        expect(j["rejected_records"] == 1, f"{name}: lenient counted {j['rejected_records']}")
        t = run(a.cli, "replay", path, "--lenient", "--quiet").stdout
        expect("skipped records (--lenient)" in t, f"{name}: lenient summary does not say what was skipped")
        print(f"{name}: {p.stderr.strip()}  | --lenient: 1 skipped, {j['samples']} samples")
    # metadata the core cannot follow is an error; an outage record it cannot read is counted
    rate = os.path.join(a.work, "bad_rate.log")
    open(rate, "w").writelines([lines[0], "0 M sample_rate_hz 500\n"] + lines[1:])
    p = run(a.cli, "replay", rate, "--quiet", check=False)
    expect(p.returncode == 1 and "sample_rate_hz 500 is outside" in p.stderr and p.stdout == "", p.stderr)
    meta = os.path.join(a.work, "bad_meta.log")
    open(meta, "w").writelines([lines[0], "0 M outage 5000000 soon\n"] + lines[1:])
    j = replay_json(a, meta)
    expect(j["bad_meta"] == 1 and "outage_v_err_max_mps" not in j, f"bad M outage: {j['bad_meta']}")
    print(f"sample rate 500 Hz: {p.stderr.strip()} | unreadable M outage: counted (bad_meta 1)")


def record_roundtrip(a):
    src = sim(a, "rt_src.log", "car-highway", "--seconds", "200", "--outage", "120:140")
    rec = os.path.join(a.work, "rt_rec.log")
    c1, c2 = os.path.join(a.work, "rt1.csv"), os.path.join(a.work, "rt2.csv")
    j1 = replay_json(a, src, "--record", rec, "--csv", c1, "--outage", "60:70")
    j2 = replay_json(a, rec, "--csv", c2)
    for k in ["samples", "epochs", "v_rss_mps", "pos_rss_m", "resets", "bias_mean", "bias_rms", "can_frames",
              "serial_bytes"]:
        expect(j1[k] == j2[k], f"{k}: {j1[k]} from the original, {j2[k]} from the recording")
    cols = lambda p: [l.split(",")[1:9] for l in open(p)]
    expect(cols(c1) == cols(c2), "per-sample solutions differ between the original and the recording")
    show("original", j1)
    show("recording", j2)
    print(f"recording {os.path.getsize(rec)} bytes; per-sample solutions identical over {j1['samples']} samples")
    # the board's own raw-record output (oa_app record_raw through serial_write)
    raw, c3, c4 = os.path.join(a.work, "rt_raw.log"), os.path.join(a.work, "rt3.csv"), os.path.join(a.work, "rt4.csv")
    j3 = replay_json(a, src, "--record-raw", raw, "--csv", c3, "--outage", "60:70")
    j4 = replay_json(a, raw, "--csv", c4)
    for k in ["samples", "epochs", "v_rss_mps", "pos_rss_m", "resets", "bias_mean", "bias_rms", "can_frames"]:
        expect(j3[k] == j4[k] == j1[k], f"{k}: {j3[k]} original, {j4[k]} from the core's recording")
    expect(cols(c3) == cols(c4) == cols(c1), "per-sample solutions differ with the core's own recording")
    print(f"core raw-record output {os.path.getsize(raw)} bytes ({j3['serial_bytes']} serial bytes): "
          f"replays to identical solutions")
    # with the receiver's PPS (P records): both recordings keep the edges, and replay the same
    psrc = sim(a, "rt_pps.log", "car-highway", "--seconds", "200", "--outage", "120:140", "--pps")
    praw, prec = os.path.join(a.work, "rt_pps_raw.log"), os.path.join(a.work, "rt_pps_rec.log")
    c5, c6, c7 = (os.path.join(a.work, f"rt{i}.csv") for i in (5, 6, 7))
    j5 = replay_json(a, psrc, "--record-raw", praw, "--csv", c5)
    j6 = replay_json(a, praw, "--csv", c6)
    replay_json(a, psrc, "--record", prec)
    j7 = replay_json(a, prec, "--csv", c7)
    n_p = sum(1 for r in read_log(psrc) if r[1] == "P")
    expect(n_p == 180, f"200 s with a 20 s outage should have 180 PPS edges, has {n_p}")
    expect(j5["core"]["pps_marks"] == j6["core"]["pps_marks"] == j7["core"]["pps_marks"] == n_p
           and j5["pps_records"] == n_p, f"PPS edges lost: {n_p} in the log, {j5['core']['pps_marks']} / "
           f"{j6['core']['pps_marks']} / {j7['core']['pps_marks']} taken")
    expect(cols(c5) == cols(c6) == cols(c7), "per-sample solutions differ with PPS in the recording")
    print(f"with PPS: {n_p} edges, both recordings keep them and replay to identical solutions")


def outputs(a):
    import can
    path = sim(a, "out.log", "car-level")
    dump, ser = os.path.join(a.work, "out.candump"), os.path.join(a.work, "out.nmea")
    j = replay_json(a, path, "--candump", dump, "--nmea-out", ser)
    pat = re.compile(r"^\(\d+\.\d{6}\) vcan0 ([0-9A-F]{3}|[0-9A-F]{8})#([0-9A-F]{2}){0,8}$")
    lines = open(dump).read().splitlines()
    expect(all(pat.match(l) for l in lines), "a candump line is not in candump -L format")
    frames = list(can.CanutilsLogReader(dump))
    expect(len(frames) == j["can_frames"] == len(lines), f"{len(frames)} frames read, {j['can_frames']} sent")
    expect(os.path.getsize(ser) == j["serial_bytes"], "serial bytes written != counted")
    sentences = open(ser, newline="").read().split("\r\n")
    expect(sentences[-1] == "", "serial output does not end in CR LF")
    for line in sentences[:-1]:
        pynmea2.parse(line, check=True)  # every sentence the core wrote has a valid checksum
    # can-utils' own reader of candump -L logs
    asc = subprocess.run(["log2asc", "-I", dump, "vcan0"], capture_output=True, text=True)
    rx = [l for l in asc.stdout.splitlines() if " Rx " in l]
    expect(asc.returncode == 0 and len(rx) == len(lines), f"log2asc read {len(rx)} of {len(lines)} frames")
    print(f"{len(frames)} CAN frames (python-can and can-utils' log2asc read them all), {j['serial_bytes']} serial bytes = {len(sentences) - 1} sentences pynmea2 parses")


def _comma(a, label, *opts):
    seg = os.path.join(a.data, "comma2k19-rav4")
    # one file per case: comma2k19 and comma2k19_outage run in parallel under ctest -j
    path = os.path.join(a.work, "comma_replay" + ("_" + "_".join(o.strip("-").replace(":", "-") for o in opts) if opts else "") + ".log")
    run(a.cli, "import", "comma2k19", seg, "-o", path)
    j = replay_json(a, path, *opts)
    show(label, j)
    expect(j.get("reference") == "ref", "CAN speed not used as the reference")
    for k in TRUTH_KEYS:
        expect(k in j, f"JSON lacks {k}")
    expect(j["v_err_rms_mps"] < 3.0, "speed error against CAN above 3 m/s RMS")
    return j


def comma2k19(a):
    _comma(a, "comma2k19, GPS throughout")


def comma2k19_outage(a):
    j = _comma(a, "comma2k19, GPS outage over the last 20 s", "--outage", "40:100")
    for k in OUTAGE_KEYS:
        expect(k in j, f"JSON lacks {k}")


def _config_define(name):
    """A #define of the firmware's headers (the bound the firmware itself uses, not a copy):
    shared options live in firmware/oa_config.h, a module's own tuning in its header."""
    fw = os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "..", "firmware")
    for hdr in sorted(glob.glob(os.path.join(fw, "*.h"))):
        m = re.search(r"#define %s \(?(-?\d+)" % name, open(hdr).read())
        if m:
            return int(m.group(1))
    expect(False, f"{name} not #defined in any firmware/*.h")


def vehicle(a):
    """`replay --vehicle car` on every simulator scenario, with long outages, the gyro and faults
    that push the bias (ADC rail, spikes, receiver reset): every solution (CSV) and every $POAX
    has speed >= 0 and |bias| <= the filter's bound, no outage error beyond 3 sigma; two replays of a log give the same bytes
    (CSV, serial, CAN). The thesis' window strategy on the same logs does go below 0 (what the clamp is for)."""
    bias_max = _config_define("OA_VKF_BIAS_MAX_MMPS2") / 1000.0
    cases = [(scen, scen, [], []) for scen in ("car-level", "car-tilt", "car-highway", "car-hilly", "ultralight")]
    cases += [
        ("highway-outage-300s", "car-highway", ["--outage", "60:360"], []),
        ("highway-outage-60s", "car-highway", ["--outage", "310:370"], []),
        ("hilly-outage-60s", "car-hilly", ["--outage", "100:160"], []),
        ("level-outage-30s", "car-level", ["--outage", "40:70"], []),
        ("hilly-outage-120s-gyro", "car-hilly", ["--outage", "200:320", "--gyro"], ["--gyro"]),
        ("tilt-adc-rail", "car-tilt", ["--fault", "adc-rail:30:5"], []),
        ("highway-spikes-reset", "car-highway", ["--fault", "spike:50", "--fault", "receiver-reset:150"], []),
    ]
    thesis_below_zero = 0
    for name, scen, sim_opts, replay_opts in cases:
        path = sim(a, f"vehicle_{name}.log", scen, *sim_opts)
        outs = []
        for rep in range(2):
            csv_p, ser, dump = (os.path.join(a.work, f"vehicle_{name}_{rep}.{x}") for x in ("csv", "nmea", "candump"))
            run(a.cli, "replay", path, "--quiet", "--vehicle", "car", "--csv", csv_p, "--nmea-out", ser, "--candump", dump,
                *replay_opts)
            outs.append(tuple(open(p, "rb").read() for p in (csv_p, ser, dump)))
        expect(outs[0] == outs[1], f"{name}: two replays of the same log differ")
        lines = outs[0][0].decode().splitlines()
        head = lines[0].split(",")
        i_v, i_b = head.index("speed_mps"), head.index("bias_mps2")
        rows = [l.split(",") for l in lines[1:]]
        speeds = [float(r[i_v]) for r in rows]
        biases = [float(r[i_b]) for r in rows]
        poax = [l.split("*")[0].split(",") for l in outs[0][1].decode().split("\r\n") if l.startswith("$POAX,")]
        p_speeds = [float(f[2]) for f in poax]
        p_biases = [float(f[4]) for f in poax if f[4] != ""]
        print(f"vehicle {name}: {len(rows)} solutions, {len(poax)} $POAX, speed_min_mps {min(speeds):.4f}, "
              f"bias_abs_max_mps2 {max(map(abs, biases)):.5f} (bound {bias_max}), $POAX speed_min_mps {min(p_speeds):.3f}")
        expect(len(rows) > 800 and len(poax) == len(rows), f"{name}: {len(rows)} solutions, {len(poax)} $POAX")
        expect(min(speeds) >= 0.0 and min(p_speeds) >= 0.0, f"{name}: a speed below 0 was output")
        expect(max(map(abs, biases)) <= bias_max and max(map(abs, p_biases)) <= bias_max,
               f"{name}: |bias| above {bias_max} m/s^2 was output")
        if "--outage" in sim_opts:
            # issue 13's robustness assert: no outage error beyond 3 sigma of the core's own sigma
            # ($POAX's, 1 mm/s resolution). Asserted where the outage holds no sensor fault; the
            # 300 s outage holds one of the simulator's 15 deg mount tilt steps (a 2.5 m/s^2 bias
            # jump no filter can see without GPS): printed, not asserted.
            frm, to = (float(x) for x in sim_opts[sim_opts.index("--outage") + 1].split(":"))
            i_t, i_truth = head.index("t_s"), head.index("truth_speed_mps")
            ratio = max((abs(float(r[i_v]) - float(r[i_truth])) / max(float(f[5]), 1e-3)
                         for r, f in zip(rows, poax) if frm <= float(r[i_t]) < to and f[5] != ""), default=0.0)
            tilt_inside = scen == "car-highway" and frm < 300.0 and to > 90.0 and to - frm > 100.0
            print(f"vehicle {name}: outage {frm:g}-{to:g} s, max |error| / sigma {ratio:.2f}"
                  + (" (a tilt step inside: not asserted)" if tilt_inside else ""))
            expect(tilt_inside or ratio <= 3.0, f"{name}: an outage error of {ratio:.2f} sigma")
        thesis_csv = os.path.join(a.work, f"vehicle_{name}_thesis.csv")
        run(a.cli, "replay", path, "--quiet", "--strategy", "window", "--csv", thesis_csv, *replay_opts)
        t_lines = open(thesis_csv).read().splitlines()
        thesis_below_zero += any(float(l.split(",")[i_v]) < 0.0 for l in t_lines[1:])
    print(f"vehicle: {len(cases)} logs; the thesis' window strategy outputs a speed below 0 on {thesis_below_zero} of them")
    expect(thesis_below_zero >= 3, "the logs no longer drive a speed below 0: the check lost its teeth")


def bench_1h(a):
    path = sim(a, "bench.log", "car-highway", "--seconds", "3600", "--no-truth")
    best = None
    for _ in range(3):
        j = replay_json(a, path)
        best = j if best is None or j["cpu_s"] < best["cpu_s"] else best
    build = os.path.basename(os.path.dirname(os.path.dirname(os.path.dirname(a.cli))))
    print(f"bench: {best['samples']} samples, {best['epochs']} epochs, {best['log_s']:.0f} s of log replayed in "
          f"{best['cpu_s'] * 1000:.1f} ms CPU ({best['wall_s'] * 1000:.1f} ms wall), best of 3 = "
          f"{best['log_s'] / best['cpu_s']:.0f}x real time on CPU time [{build} build; "
          f"the figure to quote is tools/bench_replay.sh on host-release]")


def _on_tty(cmd):
    """Run cmd with stderr on a pseudo-terminal; returns (exit code, what the terminal got)."""
    import pty
    import select
    master, slave = pty.openpty()
    p = subprocess.Popen(cmd, stdout=subprocess.DEVNULL, stderr=slave)
    os.close(slave)
    got = b""
    while True:
        ready, _, _ = select.select([master], [], [], 0.2)
        if ready:
            try:
                chunk = os.read(master, 65536)
            except OSError:
                break
            if not chunk:
                break
            got += chunk
        elif p.poll() is not None:
            break
    os.close(master)
    return p.wait(), got.decode(errors="replace")


def progress_bar(a):
    """The bar is drawn on a terminal, and not with --quiet or on a pipe. The bar waits for a
    replay to have run 1 s; ONEAXIS_PROGRESS_AFTER_S=0 takes the wait out so a short log will do."""
    path = sim(a, "bar.log", "car-highway", "--seconds", "3600", "--no-truth")
    os.environ["ONEAXIS_PROGRESS_AFTER_S"] = "0"
    rc, tty = _on_tty([a.cli, "replay", path])
    expect(rc == 0 and "replay [" in tty and "100%" in tty, f"no progress bar on a terminal: {tty[-200:]!r}")
    rc, quiet = _on_tty([a.cli, "replay", path, "--quiet"])
    expect(rc == 0 and "replay [" not in quiet, "--quiet drew a bar")
    piped = run(a.cli, "replay", path)
    expect("replay [" not in piped.stderr, "a bar on a pipe")
    print(f"progress bar on a terminal ({tty.count('%')} updates), none with --quiet or on a pipe")


def _untimed(text):
    """A replay's JSON or table without its wall and CPU times (the only run-to-run difference)."""
    text = re.sub(r'"(wall_s|cpu_s)": [0-9.e+-]+', "", text)
    return "\n".join(l for l in text.splitlines() if "replay took" not in l)


def cli_conventions(a):
    """Issue 15 item 5: --opt=value and -- for every command, '-' as standard input/output for
    files, exit 1 with one line when a replay has no figures or its CAN frames were not sent,
    --help with one line per option, progress only on a terminal."""
    log = sim(a, "conv.log", "car-highway", "--seconds", "120")
    base = run(a.cli, "replay", log, "--json", "--quiet", "--window", "5", "--strategy", "window").stdout
    # --opt=value is --opt value; a flag given a value is refused
    eq = run(a.cli, "replay", log, "--json", "--quiet", "--window=5", "--strategy=window").stdout
    expect(_untimed(eq) == _untimed(base), "--window=5 --strategy=window differs from --window 5 --strategy window")
    for cmd in (("replay", log, "--json=1"), ("nmea", "x.nmea", "--epochs=yes"), ("simulate", "--no-truth=0")):
        p = run(a.cli, *cmd, check=False)
        expect(p.returncode == 2 and "takes no value" in p.stderr and p.stdout == "",
               f"oneaxis {' '.join(cmd)}: exit {p.returncode}, {p.stderr!r}")
    p1 = run(a.cli, "simulate", "--scenario=car-level", "--seconds=20", "--seed=3", "-o", "-").stdout
    p2 = run(a.cli, "simulate", "--scenario", "car-level", "--seconds", "20", "--seed", "3", "-o", "-").stdout
    expect(p1 == p2 and p1.startswith("#oneaxis-log 1\n"), "simulate --opt=value or -o - differs")
    # -- ends the options: a file whose name starts with '-'
    odd = os.path.join(a.work, "-odd.log")
    shutil.copy(log, odd)
    p = subprocess.run([a.cli, "replay", "--json", "--quiet", "--window", "5", "--strategy", "window", "--",
                        "-odd.log"], capture_output=True, text=True, cwd=a.work)
    expect(p.returncode == 0 and _untimed(p.stdout.replace("./-odd.log", log)) == _untimed(base),
           f"replay -- -odd.log: exit {p.returncode} {p.stderr!r}")
    p = run(a.cli, "replay", log, "--", "--json", check=False)
    expect(p.returncode == 2 and "one log file only" in p.stderr, f"after --, --json is a file: {p.stderr!r}")
    # '-': the log from standard input, each output to standard output (the summary then on stderr)
    data = open(log, "rb").read()
    p = subprocess.run([a.cli, "replay", "-", "--json", "--quiet", "--window", "5", "--strategy", "window"],
                       input=data, capture_output=True)
    expect(p.returncode == 0 and _untimed(p.stdout.decode().replace('"file": "-"', '"file": "%s"' % log))
           == _untimed(base), f"replay - (stdin): exit {p.returncode} {p.stderr[-300:]!r}")
    for opt in ("--csv", "--nmea-out", "--candump", "--record"):
        f = os.path.join(a.work, "conv.out")
        run(a.cli, "replay", log, "--quiet", opt, f)
        p = subprocess.run([a.cli, "replay", log, "--quiet", "--json", opt, "-"], capture_output=True)
        expect(p.returncode == 0 and p.stdout == open(f, "rb").read() and b'"samples"' in p.stderr,
               f"replay {opt} -: stdout is not the file, or the summary is not on stderr ({p.returncode})")
    p = run(a.cli, "score", "--out", "-", check=False)
    expect(p.returncode == 2 and "--out wants a folder" in p.stderr, f"score --out -: {p.stderr!r}")
    p = run(a.cli, "replay", log, "--csv", "-", "--nmea-out", "-", check=False)
    expect(p.returncode == 2 and "only one output can be '-'" in p.stderr, f"two '-' outputs: {p.stderr!r}")
    if os.path.exists(os.path.join(a.work, "-")):
        os.remove(os.path.join(a.work, "-"))
    subprocess.run([a.cli, "replay", log, "--quiet", "--csv", "-"], capture_output=True, cwd=a.work)
    expect(not os.path.exists(os.path.join(a.work, "-")), "--csv - made a file named '-'")
    # import: one input from standard input, the log to standard output; score: a LOG of '-'
    nmea, acc = os.path.join(a.data, "gpsd", "garmin15x.log"), os.path.join(a.work, "conv_accel.csv")
    with open(acc, "w") as f:
        f.write("time_s,accel_mps2\n" + "".join(f"{i / 50:.4f},{0.5 * math.sin(0.006 * i) - 0.2:.5f}\n"
                                                 for i in range(3000)))
    imp = os.path.join(a.work, "conv_imp.log")
    run(a.cli, "import", "nmea-csv", "--nmea", nmea, "--accel", acc, "-o", imp)
    with open(nmea, "rb") as f:
        p = subprocess.run([a.cli, "import", "nmea-csv", "--nmea", "-", "--accel=" + acc, "-o", "-"], stdin=f,
                           capture_output=True)
    body = lambda b: [l for l in b.decode().splitlines() if " M source " not in l]
    expect(p.returncode == 0 and body(p.stdout) == body(open(imp, "rb").read()), f"import --nmea -: {p.stderr!r}")
    p = run(a.cli, "import", "nmea-csv", "--nmea", "-", "--accel", "-", "-o", "x", check=False)
    expect(p.returncode == 2 and "only one input can be '-'" in p.stderr, f"import, two '-' inputs: {p.stderr!r}")
    comma = os.path.join(a.work, "conv_comma.log")
    run(a.cli, "import", "comma2k19", os.path.join(a.data, "comma2k19-rav4"), "-o", comma)
    s1 = run(a.cli, "score", comma, "--json").stdout
    with open(comma, "rb") as f:
        s2 = subprocess.run([a.cli, "score", "-", "--json"], stdin=f, capture_output=True, text=True)
    norm = lambda t, name: re.sub(r'"wall_s": [0-9.]+', "", t).replace('"%s"' % name, '"LOG"')
    expect(s2.returncode == 0 and norm(s2.stdout, "-") == norm(s1, "conv_comma"), f"score -: {s2.stderr[-300:]!r}")
    # no figures: one line that says why, and no 0.000 figures in the summary; exit 1 when no
    # sample could be read, 3 when the replay ran (its outputs written) but had no GPS epoch or
    # the bias never converged (issue 15: exit 0 only when the job did what was asked)
    short = sim(a, "conv_short.log", "car-level", "--seconds", "5")
    p = run(a.cli, "replay", short, "--quiet", check=False)
    lines = p.stderr.strip().splitlines()
    expect(p.returncode == 3 and len(lines) == 1 and "no figures: the bias never converged" in lines[0]
           and short in lines[0], f"short replay: exit {p.returncode}, stderr {p.stderr!r}")
    expect("figures                      none: the bias never converged" in p.stdout and "RSS" not in p.stdout
           and "0.000 m/s" not in p.stdout, f"short replay printed figures: {p.stdout!r}")
    bad = os.path.join(a.work, "conv_bad.log")
    with open(bad, "w") as f:
        f.write("#oneaxis-log 1\n1000 A zz\n2000 A qq\n")
    p = run(a.cli, "replay", bad, "--quiet", "--lenient", check=False)
    expect(p.returncode == 1 and "no figures: no accelerometer sample could be read (2 bad records" in p.stderr,
           f"every record bad: exit {p.returncode} {p.stderr!r}")
    # --can on an interface that is not there: the frames are counted as failures, exit 1
    p = run(a.cli, "replay", log, "--quiet", "--can", "oanosuch0", check=False)
    expect(p.returncode == 1 and "--can oanosuch0:" in p.stderr and "CAN frames not sent" in p.stderr,
           f"--can absent: exit {p.returncode} {p.stderr[-300:]!r}")
    # --help: one line per option, every command
    for cmd, opts in (("replay", ("--csv OUT", "--strategy S", "--outage FROM:TO", "--can IFACE")),
                      ("score", ("--json", "--out DIR", "--window S")), ("simulate", ("--scenario NAME", "-o FILE")),
                      ("tables", ("--only TEXT",)), ("nmea", ("--epochs",)), ("import", ("--accel CSV",)),
                      ("bench", ("--quick",)), ("run", ("--uart DEV", "--seconds S")), ("fault", ("--kind",))):
        p = run(a.cli, cmd, "--help")
        long = [l for l in p.stdout.splitlines() if len(l) > 120]
        expect(p.returncode == 0 and not long, f"{cmd} --help: lines over 120 characters: {long}")
        for o in opts:
            expect(any(l.startswith("  " + o) for l in p.stdout.splitlines()), f"{cmd} --help has no line for {o}")
    # progress: on a terminal only (ONEAXIS_PROGRESS_AFTER_S=0: no wait)
    os.environ["ONEAXIS_PROGRESS_AFTER_S"] = "0"
    rc, tty = _on_tty([a.cli, "tables", "--only", "4.1", "--data", a.data])
    expect(rc == 0 and "oneaxis tables: " in tty and "row " in tty, f"tables: no progress on a terminal: {tty[-300:]!r}")
    p = run(a.cli, "tables", "--only", "4.1", "--data", a.data)
    expect("oneaxis tables: " not in p.stderr, "tables: progress on a pipe")
    del os.environ["ONEAXIS_PROGRESS_AFTER_S"]
    gpsless = os.path.join(a.work, "conv_nogps.log")
    with open(log) as f, open(gpsless, "w") as g:
        g.writelines(l for l in f if " N " not in l)
    p = run(a.cli, "replay", gpsless, "--quiet", check=False)
    lines = p.stderr.strip().splitlines()
    expect(p.returncode == 3 and len(lines) == 1 and "no figures: no GPS epoch was applied" in lines[0],
           f"no GPS: {p.returncode} {p.stderr!r}")
    # the outputs of a replay without figures are written all the same (exit 3 is not a failure to run)
    nm = os.path.join(a.work, "conv_short.nmea")
    p = run(a.cli, "replay", short, "--quiet", "--json", "--nmea-out", nm, check=False)
    expect(p.returncode == 3 and os.path.getsize(nm) > 0 and '"samples": ' in p.stdout,
           f"short replay with --nmea-out: exit {p.returncode}, {os.path.getsize(nm)} bytes")
    print("--opt=value, --, '-' in and out, no-figures and --can exits, --help per option, progress on a tty: ok")


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--cli", required=True)
    ap.add_argument("--data", required=True)
    ap.add_argument("--work", required=True)
    ap.add_argument("check")
    a = ap.parse_args()
    os.makedirs(a.work, exist_ok=True)
    globals()[a.check](a)


if __name__ == "__main__":
    main()

#!/usr/bin/python3
"""import_errors.py - bad input to `oneaxis import` is an error or a counted skip (issue 14, item 7).

    import_errors.py --oneaxis BIN --data DIR --work DIR [--limits] [--case NAME]... [--list]

DATA is the shared data folder (comma2k19-rav4, gpsd/garmin15x.log). Each case writes a bad
input next to a good one (the comma2k19 minute copied with numpy and one array changed; the
Garmin capture with one line inserted; a synthetic accelerometer CSV), runs the import and
checks what the issue asks: exit 1 with the file and the reason on stderr, or exit 0 with the
skip counted in the summary line, a log the strict replay reads (`oneaxis replay --json`), and
nothing already accepted lost or moved (the records of the good input are all still there).
With --limits every import runs under RLIMIT_AS 1 GiB and RLIMIT_CPU 60 s (not under ASan),
so a runaway import (the issue's 3.6 GB, the endless loop) fails its case instead of the machine.

Cases (issue 14, item 7):
  accel-span        accelerometer CSV rows 10^7 s apart (was: > 3.6 GB)
  accel-gap         a 1000 s gap in the accelerometer CSV: left out and counted, not 10^4 samples
  gnss-csv-far      a --gnss-csv row at 10^7 s, after rows at 1000 s (was: 10^7 seconds walked, exit 0)
  gnss-csv-before   solution seconds before the accelerometer starts: counted
  bad-date          --date 310299 and 290223 (was: written into every RMC)
  gnss-csv-huge     a --gnss-csv velocity of 1e300 (was: an RMC speed of "inf", 300-digit fields)
  gnss-csv-coarse   --gnss-csv times at 1e17 s, 16 s apart (was: `sec += 1.0` stalled: endless)
  bad-checksum      a bad-checksum $GPGGA,235959 in the capture (was: the rest shifted by a day)
  utc-malformed     checksum-valid GGAs timed -10000 and 1200nan (was: hour -1: the rest a day on)
  long-line         NMEA lines of 200 and 600 characters (was: N records replay refuses)
  binary-line       a 150-byte line with noise, a line with a NUL (was: cut to 108 bytes, cut at the NUL)
  unreadable        --nmea and --accel naming a directory (was: "no time-stamped NMEA sentence")
  epoch-overrun     1500 lines without a time in one epoch (was: stamped 1.5 s on, into later epochs, uncounted)
  cr-only           the capture with CR-only line ends (was: one line kept, the rest dropped uncounted)
  nmea-days         valid UTCs alternating 13:00 / 00:00: a midnight each, 3 days (was: stamps 3 days on)
  imu-far           an IMU time of t0 + 5e8 s (was: an endless 32-bit loop counter)
  imu-backwards     IMU times that do not increase, and a NaN IMU time
  gnss-before-t0    a GNSS time before t0 (was: a stamp of 2^64 - 10^8 us)
  accel-nan         NaN and inf accelerations (was: code 0 through an undefined conversion)
  gnss-nan          NaN/inf latitude, speed, altitude, UTC (was: `nan` in GGA/RMC/PGRMV, date 0208-29)
  can-gyro-nan      NaN CAN speed and gyro rate (was: `R nan`, an undefined lround)
  shape-3d          an accelerometer array of shape (N,1,3) (was: read as N x 1)
  shape-py2         Python 2's shape (6256L, 3L) (was: read as 1-D, N x 1)

Prints "import-errors CASE: ... OK|FAIL (...)" per case and "import-errors: N passed, M failed".
"""
import argparse
import json
import math
import os
import re
import resource
import shutil
import subprocess
import sys

import numpy as np

STREAMS = ("IMU/accelerometer", "IMU/gyro", "GNSS/live_gnss_ublox", "CAN/speed")
MAX_SPAN_S = 172800


class Fail(Exception):
    pass


def expect(cond, msg):
    if not cond:
        raise Fail(msg)


def checksum(body):
    c = 0
    for ch in body:
        c ^= ord(ch)
    return "%02X" % c


class Ctx:
    def __init__(self, a):
        self.bin, self.data, self.limits = a.oneaxis, a.data, a.limits
        self.work = a.work
        self.maxrss_mb = 0.0

    def _limit(self):
        resource.setrlimit(resource.RLIMIT_AS, (1 << 30, 1 << 30))
        resource.setrlimit(resource.RLIMIT_CPU, (60, 60))

    def run(self, *args):
        """(exit code, stderr) of oneaxis ARGS; a signal (the CPU limit) is a negative code."""
        p = subprocess.Popen([self.bin, *args], stdout=subprocess.DEVNULL, stderr=subprocess.PIPE,
                             preexec_fn=self._limit if self.limits else None)
        err = p.stderr.read().decode(errors="replace")
        _, status, ru = os.wait4(p.pid, 0)
        p.returncode = os.waitstatus_to_exitcode(status)
        self.maxrss_mb = max(self.maxrss_mb, ru.ru_maxrss / 1024.0)
        return p.returncode, err

    def replay(self, log):
        p = subprocess.run([self.bin, "replay", log, "--json", "--quiet"], stdout=subprocess.PIPE,
                           stderr=subprocess.PIPE, text=True)
        # exit 3: the import replays but has no figures (a long gap: the bias never converges)
        ok = p.returncode == 0 or (p.returncode == 3 and "no figures: " in p.stderr)
        expect(ok, f"replay of {os.path.basename(log)}: exit {p.returncode}: {p.stderr.strip()[-300:]}")
        return json.loads(p.stdout)


def read_log(path):
    """Records of a log as (t_us, type, rest); every line must parse."""
    recs = []
    with open(path, "rb") as f:
        expect(f.readline() == b"#oneaxis-log 1\n", f"{path}: no version line")
        for raw in f:
            line = raw.decode("ascii").rstrip("\n")
            if line.startswith("#"):
                continue
            t, typ, rest = (line.split(" ", 2) + [""])[:3]
            if not (typ == "M" and rest.startswith("source ")):  # names the input's path
                recs.append((int(t), typ, rest))
    return recs


# ---------------------------------------------------------------- nmea-csv
def accel_csv(path, times):
    with open(path, "w") as f:
        f.write("time_s,accel_mps2\n")
        for t in times:
            f.write(f"{t:.4f},{0.5 * math.sin(0.3 * t) - 0.2:.5f}\n")


def nmea_import(c, d, nmea, csv, out, *extra):
    return c.run("import", "nmea-csv", "--nmea", nmea, "--accel", csv, *extra, "-o", os.path.join(d, out))


def case_accel_span(c, d):
    csv = os.path.join(d, "accel.csv")
    times = [i / 50.0 for i in range(3000)]
    accel_csv(csv, times + [times[-1] + 1e7])
    rc, err = nmea_import(c, d, os.path.join(c.data, "gpsd", "garmin15x.log"), csv, "span.log")
    expect(rc == 1, f"exit {rc}, want 1 (an error): {err.strip()[-300:]}")
    expect(f"{csv}:3002:" in err and "2 days" in err and "split" in err,
           f"stderr does not name the file, line and limit: {err.strip()}")
    return f"exit 1: {err.strip().splitlines()[-1]}"


def case_accel_gap(c, d):
    csv = os.path.join(d, "accel.csv")
    times = [i / 50.0 for i in range(1500)] + [1000.0 + i / 50.0 for i in range(1500, 3000)]
    accel_csv(csv, times)
    rc, err = nmea_import(c, d, os.path.join(c.data, "gpsd", "garmin15x.log"), csv, "gap.log")
    expect(rc == 0, f"exit {rc}: {err.strip()[-300:]}")
    recs = read_log(os.path.join(d, "gap.log"))
    A = [r for r in recs if r[1] == "A"]
    expect(len(A) < 700, f"{len(A)} samples from 60 s of rows (the gap filled)")
    expect(re.search(r"1 gap over 5 s left out \(10000 samples\)", err), f"gap not counted: {err.strip()}")
    idx = [int(r[2].split()[0]) for r in A]
    expect(idx[299] == 299 and idx[300] == 10300 and A[300][0] == 10301 * 100000,
           f"samples around the gap: {idx[298:302]}, {A[300][0]} us")
    j = c.replay(os.path.join(d, "gap.log"))
    return f"{len(A)} samples, {j['core']['epochs']} epochs; {err.strip().splitlines()[0][16:]}"


def gnss_rows(path, times):
    with open(path, "w") as f:
        f.write("t,lat_deg,lon_deg,height_m,vn_mps,ve_mps,vu_mps\n")
        for t in times:
            f.write(f"{t:.2f},39.7,-105.1,1600.0,{5.0 + 0.01 * t:.3f},1.0,0.0\n")


def case_gnss_csv_far(c, d):
    gnss, csv = os.path.join(d, "gnss.csv"), os.path.join(d, "accel.csv")
    gnss_rows(gnss, [1000.0 + 0.25 * i for i in range(240)] + [1e7])
    accel_csv(csv, [1000.0 + i / 50.0 for i in range(3000)])
    rc, err = c.run("import", "nmea-csv", "--gnss-csv", gnss, "--accel", csv, "-o", os.path.join(d, "far.log"))
    expect(rc == 1, f"exit {rc}, want 1: {err.strip()[-300:]}")
    expect(f"{gnss}:242:" in err and "2 days" in err, f"stderr: {err.strip()}")
    return f"exit 1: {err.strip().splitlines()[-1]}"


def case_gnss_csv_before(c, d):
    gnss, csv = os.path.join(d, "gnss.csv"), os.path.join(d, "accel.csv")
    gnss_rows(gnss, [1000.0 + 0.25 * i for i in range(280)])
    accel_csv(csv, [1010.0 + i / 50.0 for i in range(3000)])
    rc, err = c.run("import", "nmea-csv", "--gnss-csv", gnss, "--accel", csv, "-o", os.path.join(d, "before.log"))
    expect(rc == 0, f"exit {rc}: {err.strip()[-300:]}")
    # seconds 1000..1007 + 2 s latency end before 1010: 8 seconds not in the log
    expect("8 before the log" in err, f"seconds before the log not counted: {err.strip()}")
    c.replay(os.path.join(d, "before.log"))
    return err.strip().splitlines()[0][16:]


def case_gnss_csv_huge(c, d):
    gnss, csv = os.path.join(d, "gnss.csv"), os.path.join(d, "accel.csv")
    gnss_rows(gnss, [1000.0 + 0.25 * i for i in range(240)])
    with open(gnss) as f:
        rows = f.read().split("\n")
    rows[41] = "1010.00,39.7,-105.1,1600.0,1e300,1.0,0.0"
    with open(gnss, "w") as f:
        f.write("\n".join(rows))
    accel_csv(csv, [1000.0 + i / 50.0 for i in range(3000)])
    rc, err = c.run("import", "nmea-csv", "--gnss-csv", gnss, "--accel", csv, "-o", os.path.join(d, "huge.log"))
    expect(rc == 1, f"exit {rc}, want 1: {err.strip()[-300:]}")
    expect(f"{gnss}: at time 1010.000 height 1600 m / velocity 1e+300" in err and "out of range" in err,
           f"stderr: {err.strip()}")
    return f"exit 1: {err.strip().splitlines()[-1]}"


def case_gnss_csv_nan_row(c, d):
    """A --gnss-csv row with nan, inf, text or nothing in a selected column is left out and counted
    in the summary line (the repeat attack of issue 14: dropped silently, summary as clean)."""
    gnss, csv = os.path.join(d, "gnss.csv"), os.path.join(d, "accel.csv")
    gnss_rows(gnss, [1000.0 + 0.25 * i for i in range(240)])
    with open(gnss) as f:
        rows = f.read().split("\n")
    rows[41] = "1010.00,39.7,-105.1,1600.0,nan,1.0,0.0"
    rows[42] = "1010.25,39.7,-105.1,,1.0,1.0,0.0"
    rows[43] = "1010.50,39.7,-105.1,1600.0,abc,1.0,0.0"
    with open(gnss, "w") as f:
        f.write("\n".join(rows))
    accel_csv(csv, [1000.0 + i / 50.0 for i in range(3000)])
    rc, err = c.run("import", "nmea-csv", "--gnss-csv", gnss, "--accel", csv, "-o", os.path.join(d, "nanrow.log"))
    expect(rc == 0, f"exit {rc}: {err.strip()[-300:]}")
    expect(f"3 rows skipped: no number in a selected column, the first at {gnss}:42" in err,
           f"bad rows not counted: {err.strip()}")
    c.replay(os.path.join(d, "nanrow.log"))
    return err.strip().splitlines()[0][16:]


def case_gnss_csv_coarse(c, d):
    gnss, csv = os.path.join(d, "gnss.csv"), os.path.join(d, "accel.csv")
    gnss_rows(gnss, [1e17 + 16.0 * i for i in range(20)])
    accel_csv(csv, [1000.0 + i / 50.0 for i in range(3000)])
    rc, err = c.run("import", "nmea-csv", "--gnss-csv", gnss, "--accel", csv, "-o", os.path.join(d, "coarse.log"))
    expect(rc == 1, f"exit {rc}, want 1: {err.strip()[-300:]}")
    expect(f"{gnss}:2: time 1e+17 beyond +-1e10 s" in err, f"stderr: {err.strip()}")
    return f"exit 1: {err.strip().splitlines()[-1]}"


def case_bad_date(c, d):
    gnss, csv = os.path.join(d, "gnss.csv"), os.path.join(d, "accel.csv")
    gnss_rows(gnss, [1000.0 + 0.25 * i for i in range(240)])
    accel_csv(csv, [1000.0 + i / 50.0 for i in range(3000)])
    out = []
    for date, text in (("310299", "--date wants DDMMYY (the RMC date), not '310299'"),
                       ("290223", "--date 290223: 29 February 2023 is not a date")):
        rc, err = c.run("import", "nmea-csv", "--gnss-csv", gnss, "--accel", csv, "--date", date,
                        "-o", os.path.join(d, "date.log"))
        expect(rc == 2 and text in err, f"--date {date}: exit {rc}: {err.strip()[-300:]}")
        out.append(err.strip().splitlines()[0])
    rc, err = c.run("import", "nmea-csv", "--gnss-csv", gnss, "--accel", csv, "--date", "290224",
                    "-o", os.path.join(d, "date.log"))
    expect(rc == 0, f"--date 290224 (a leap day): exit {rc}: {err.strip()[-300:]}")
    return "exit 2: " + " / ".join(out) + "; 290224 accepted"


def garmin_lines(c):
    with open(os.path.join(c.data, "gpsd", "garmin15x.log"), "rb") as f:
        return f.read().split(b"\n")


def insert_after(lines, prefix, k, new):
    """lines with new inserted after the k-th line that starts with prefix."""
    idx = [i for i, l in enumerate(lines) if l.startswith(prefix)][k]
    return lines[:idx + 1] + [new] + lines[idx + 1:]


def clean_nmea(c, d, csv):
    accel_csv(csv, [i / 50.0 for i in range(3000)])
    rc, err = nmea_import(c, d, os.path.join(c.data, "gpsd", "garmin15x.log"), csv, "clean.log")
    expect(rc == 0, f"clean import: exit {rc}: {err}")
    return read_log(os.path.join(d, "clean.log"))


def kept_in_place(c, d, bad, count_text):
    """The capture with the line bad inserted after its third RMC imports as the clean one
    does plus that line: nothing a day on."""
    csv = os.path.join(d, "accel.csv")
    clean = clean_nmea(c, d, csv)
    path = os.path.join(d, "bad.nmea")
    with open(path, "wb") as f:
        f.write(b"\n".join(insert_after(garmin_lines(c), b"$GPRMC", 2, bad.encode())))
    rc, err = nmea_import(c, d, path, csv, "bad.log")
    expect(rc == 0, f"exit {rc}: {err.strip()[-300:]}")
    recs = read_log(os.path.join(d, "bad.log"))
    extra = [r for r in recs if r[1] == "N" and r[2] == bad]
    expect(len(extra) == 1, f"the bad line is not one N record: {extra}")
    rest = [r for r in recs if r != extra[0]]
    # the same records; the lines after the bad one in its epoch 1 ms later (one more line
    # in that second), none a day later
    moved = [(a, b) for a, b in zip(clean, rest) if a[1:] != b[1:] or not 0 <= b[0] - a[0] <= 1000]
    expect(len(rest) == len(clean) and not moved, f"{len(moved)} records moved, first {moved[:1]}")
    expect(count_text in err, f"not counted: {err.strip()}")
    shifted = sum(1 for a, b in zip(clean, rest) if a != b)
    return f"the bad line kept at {extra[0][0]} us, {shifted} lines after it 1 ms later, none moved further"


def case_bad_checksum(c, d):
    body = "GPGGA,235959,4807.0381,N,01131.0000,E,1,08,0.9,545.4,M,46.9,M,,"
    bad = "$%s*%02X" % (body, int(checksum(body), 16) ^ 0x55)
    return kept_in_place(c, d, bad, "1 failed the line check")


def case_utc_malformed(c, d):
    out = []
    for k, t in enumerate(("-10000", "1200nan")):
        body = "GPGGA,%s,4807.0381,N,01131.0000,E,1,08,0.9,545.4,M,46.9,M,," % t
        sub = os.path.join(d, str(k))
        os.makedirs(sub)
        out.append(t + ": " + kept_in_place(c, sub, "$%s*%s" % (body, checksum(body)), "0 failed the line check"))
    return "; ".join(out)


def case_long_line(c, d):
    csv = os.path.join(d, "accel.csv")
    clean = clean_nmea(c, d, csv)
    lines = garmin_lines(c)
    for n, k in ((200, 1), (600, 4)):
        body = "GPTXT,01,01,02," + "X" * (n - 19)
        lines = insert_after(lines, b"$GPRMC", k, ("$%s*%s" % (body, checksum(body))).encode())
    path = os.path.join(d, "long.nmea")
    with open(path, "wb") as f:
        f.write(b"\n".join(lines))
    rc, err = nmea_import(c, d, path, csv, "long.log")
    expect(rc == 0, f"exit {rc}: {err.strip()[-300:]}")
    recs = read_log(os.path.join(d, "long.log"))
    expect(recs == clean, f"records differ from the clean import: {[r for r in recs if r not in clean][:2]}")
    expect("2 longer than 160 characters" in err, f"not counted: {err.strip()}")
    c.replay(os.path.join(d, "long.log"))
    return err.strip().splitlines()[0][16:]


def case_binary_line(c, d):
    csv = os.path.join(d, "accel.csv")
    clean = clean_nmea(c, d, csv)
    noisy = b"$GPTXT,01,01,02," + b"\x01\xfe" * 66 + b"*00"
    nul = b"$GPGSA,A,3,02,05,11,12,18,20,25,29,\x00,,,,1.4,1.1,0.9*3D"
    lines = insert_after(insert_after(garmin_lines(c), b"$GPRMC", 1, noisy), b"$GPRMC", 4, nul)
    path = os.path.join(d, "binary.nmea")
    with open(path, "wb") as f:
        f.write(b"\n".join(lines))
    rc, err = nmea_import(c, d, path, csv, "binary.log")
    expect(rc == 0, f"exit {rc}: {err.strip()[-300:]}")
    recs = read_log(os.path.join(d, "binary.log"))
    U = [bytes.fromhex(r[2]) for r in recs if r[1] == "U"]
    expect(U == [noisy + b"\r\n", nul + b"\r\n"], f"U records {[len(u) for u in U]} bytes: not the lines whole")
    expect(len(recs) == len(clean) + 2, f"{len(recs)} records, {len(clean)} clean + 2 expected")
    j = c.replay(os.path.join(d, "binary.log"))
    return f"U records of {len(U[0])} and {len(U[1])} bytes, lines rejected by the core {j['core']['lines_rejected']}"


def case_unreadable(c, d):
    csv = os.path.join(d, "accel.csv")
    accel_csv(csv, [i / 50.0 for i in range(3000)])
    out = []
    for nmea, acc in ((d, csv), (os.path.join(c.data, "gpsd", "garmin15x.log"), d)):
        rc, err = nmea_import(c, d, nmea, acc, "x.log")
        expect(rc == 1 and f"{d}: read error: Is a directory" in err, f"exit {rc}: {err.strip()}")
        out.append(err.strip().splitlines()[-1])
    return "exit 1: " + " / ".join(out)


def case_epoch_overrun(c, d):
    csv = os.path.join(d, "accel.csv")
    accel_csv(csv, [i / 50.0 for i in range(3000)])
    body = "GPGSV,3,1,11,02,60,319,40,05,77,132,34,11,29,052,,12,11,320,"
    gsv = ("$%s*%s" % (body, checksum(body))).encode()
    path = os.path.join(d, "many.nmea")
    with open(path, "wb") as f:
        f.write(b"\n".join(insert_after(garmin_lines(c), b"$GPRMC", 2, b"\n".join([gsv] * 1500))))
    rc, err = nmea_import(c, d, path, csv, "many.log")
    expect(rc == 0, f"exit {rc}: {err.strip()[-300:]}")
    m = re.search(r"(\d+) stamped 1 s or more after their epoch", err)
    # the 1000th line of the epoch on: 500 of the inserted and the epoch's own after them
    expect(m and 500 <= int(m.group(1)) <= 520, f"not counted: {err.strip()}")
    return err.strip().splitlines()[0][16:]


def case_cr_only(c, d):
    csv = os.path.join(d, "accel.csv")
    clean = clean_nmea(c, d, csv)
    path = os.path.join(d, "cr.nmea")
    with open(path, "wb") as f:
        f.write(b"\r".join(l.rstrip(b"\r") for l in garmin_lines(c)))
    rc, err = nmea_import(c, d, path, csv, "cr.log")
    expect(rc == 0, f"exit {rc}: {err.strip()[-300:]}")
    recs = read_log(os.path.join(d, "cr.log"))
    expect(recs == clean, f"{len(recs)} records, the clean import's {len(clean)}")
    return f"{len(recs)} records, the same as with LF ends"


def case_nmea_days(c, d):
    csv = os.path.join(d, "accel.csv")
    accel_csv(csv, [i / 50.0 for i in range(3000)])
    lines = []
    for k in range(10):
        # each time twice: a jump is taken once the next time confirms it (the core's rule)
        body = "GPGGA,%s,3238.9148,N,10822.4466,W,2,08,1.1,1577.4,M,-24.6,M,," % ("130000" if (k // 2) % 2 else "000000")
        lines.append("$%s*%s" % (body, checksum(body)))
    path = os.path.join(d, "days.nmea")
    with open(path, "w") as f:
        f.write("\n".join(lines) + "\n")
    rc, err = nmea_import(c, d, path, csv, "days.log")
    expect(rc == 0, f"exit {rc}: {err.strip()[-300:]}")
    recs = read_log(os.path.join(d, "days.log"))
    last = max(r[0] for r in recs)
    # day 0 00:00, 13:00, day 1 00:00, 13:00 (37 h + 2 s) are in; day 2 00:00 (48 h + 2 s) is not;
    # each jump's first line waits until the second confirms it, then moves to its time (0 held)
    expect(last <= 172800e6 and len([r for r in recs if r[1] == "N"]) == 8, f"last stamp {last} us")
    expect("2 after the log's 2 days skipped" in err and "0 times held" in err, f"not counted: {err.strip()}")
    return f"8 lines kept (last at {last / 3.6e9:.1f} h), 2 counted after 2 days, every jump confirmed"


def case_utc_glitch(c, d):
    """One checksum-valid sentence whose time jumps (23:59:59 in a capture at 12:00) must cost its
    own time, not shift the rest of the import a day (the repeat attack of issue 14)."""
    csv = os.path.join(d, "accel.csv")
    accel_csv(csv, [i / 50.0 for i in range(3000)])
    lines = []
    for k in range(12):
        for body in ("GPRMC,1200%02d,A,3238.9148,N,10822.4466,W,10.0,90.0,150502,,,A" % k,
                     "GPGGA,1200%02d,3238.9148,N,10822.4466,W,1,08,1.1,1577.4,M,-24.6,M,," % k):
            lines.append("$%s*%s" % (body, checksum(body)))
        if k == 3:
            body = "GPGGA,235959,3238.9148,N,10822.4466,W,1,08,1.1,1577.4,M,-24.6,M,,"
            lines.append("$%s*%s" % (body, checksum(body)))
    path = os.path.join(d, "glitch.nmea")
    with open(path, "w") as f:
        f.write("\n".join(lines) + "\n")
    rc, err = nmea_import(c, d, path, csv, "glitch.log")
    expect(rc == 0, f"exit {rc}: {err.strip()[-300:]}")
    recs = [r for r in read_log(os.path.join(d, "glitch.log")) if r[1] == "N"]
    stamps = [r[0] for r in recs]
    expect(len(recs) == 25 and stamps == sorted(stamps) and stamps[-1] < 14e6,
           f"lines moved: {len(recs)} lines, last at {stamps[-1] if stamps else None} us")
    expect("1 times held" in err, f"the glitch not counted: {err.strip()}")
    c.replay(os.path.join(d, "glitch.log"))
    return f"25 lines in file order, the last at {stamps[-1] / 1e6:.3f} s; the glitch's time held, counted"


# ---------------------------------------------------------------- comma2k19
def load_segment(c):
    seg = {}
    for s in STREAMS:
        for k in ("t", "value"):
            seg[s, k] = np.load(os.path.join(c.data, "comma2k19-rav4", "processed_log", s, k))
    return seg


def save_segment(d, seg):
    for (s, k), arr in seg.items():
        os.makedirs(os.path.join(d, "processed_log", s), exist_ok=True)
        with open(os.path.join(d, "processed_log", s, k), "wb") as f:
            np.save(f, arr)  # no extension, as comma2k19 stores them


def comma_import(c, d, seg, out="out.log"):
    save_segment(d, seg)
    return c.run("import", "comma2k19", d, "-o", os.path.join(d, out))


def comma_error(c, d, seg, want_file, want_text):
    rc, err = comma_import(c, d, seg)
    expect(rc == 1, f"exit {rc}, want 1: {err.strip()[-300:]}")
    expect(want_file in err and want_text in err, f"stderr lacks '{want_file}' / '{want_text}': {err.strip()}")
    return err.strip().splitlines()[-1]


def clean_comma(c, d):
    rc, err = comma_import(c, os.path.join(d, "clean"), load_segment(c))
    expect(rc == 0, f"clean import: exit {rc}: {err}")
    return read_log(os.path.join(d, "clean", "out.log"))


def case_imu_far(c, d):
    seg = load_segment(c)
    t = seg["IMU/accelerometer", "t"].copy()
    t[-1] = t[0] + 5e8
    seg["IMU/accelerometer", "t"] = t
    return "exit 1: " + comma_error(c, d, seg, "IMU/accelerometer/t", "row 6255")


def case_imu_backwards(c, d):
    out = []
    for k, val in ((100, -1.0), (50, float("nan"))):
        seg = load_segment(c)
        t = seg["IMU/accelerometer", "t"].copy()
        t[k] = t[k - 1] + val if not math.isnan(val) else val
        seg["IMU/accelerometer", "t"] = t
        out.append(comma_error(c, d, seg, "IMU/accelerometer/t", f"row {k}"))
    return "exit 1: " + " / ".join(out)


def comma_ok(c, d, seg):
    rc, err = comma_import(c, d, seg)
    expect(rc == 0, f"exit {rc}: {err.strip()[-300:]}")
    log = os.path.join(d, "out.log")
    recs = read_log(log)
    bad = [r for r in recs if re.search(r"nan|inf", r[2], re.I)]
    expect(not bad, f"nan/inf written into the log: {bad[:2]}")
    expect(max(r[0] for r in recs) < 62e6, f"a stamp of {max(r[0] for r in recs)} us in a minute's log")
    c.replay(log)
    return recs, err


def case_gnss_before_t0(c, d):
    seg = load_segment(c)
    t = seg["GNSS/live_gnss_ublox", "t"].copy()
    t[10] = t[0] - 100.0
    seg["GNSS/live_gnss_ublox", "t"] = t
    recs, err = comma_ok(c, d, seg)
    expect("1 GNSS rows" in err, f"not counted: {err.strip()}")
    return err.strip().splitlines()[0][16:]


def case_accel_nan(c, d):
    seg = load_segment(c)
    v = seg["IMU/accelerometer", "value"].copy(order="F")
    v[100, 0], v[200, 0], v[201, 0] = np.nan, np.inf, -np.inf
    seg["IMU/accelerometer", "value"] = v
    recs, err = comma_ok(c, d, seg)
    expect("skipped: 3 IMU rows" in err, f"not counted: {err.strip()}")
    at, t0 = seg["IMU/accelerometer", "t"], min(seg["IMU/accelerometer", "t"][0], seg["GNSS/live_gnss_ublox", "t"][0])
    A = {r[0]: int(r[2].split()[1]) for r in recs if r[1] == "A"}
    for row in (100, 200):
        end_us = (math.floor((at[row] - t0) * 10 + 1e-8) + 1) * 100000
        sel = (at - t0 >= end_us / 1e6 - 0.1 - 1e-9) & (at - t0 < end_us / 1e6 - 1e-9) & np.isfinite(v[:, 0])
        want = math.floor((v[sel, 0].mean() / 3.92 + 2.5) / 5.0 * 4096 + 0.5)
        expect(A[end_us] == want, f"bin ending {end_us} us: code {A[end_us]}, want {want} (the finite rows' mean)")
    return err.strip().splitlines()[0][16:]


def case_gnss_nan(c, d):
    seg = load_segment(c)
    v = seg["GNSS/live_gnss_ublox", "value"].copy()
    ms = v[:, 3]
    on_second = np.nonzero(np.abs(ms - np.round(ms / 1000.0) * 1000.0) <= 50.0)[0]
    for row, col, val in ((on_second[5], 0, np.inf), (on_second[10], 2, np.nan), (on_second[15], 4, np.nan),
                          (on_second[20], 3, np.nan), (on_second[25], 5, np.inf), (on_second[30], 3, 1e30)):
        v[row, col] = val
    seg["GNSS/live_gnss_ublox", "value"] = v
    recs, err = comma_ok(c, d, seg)
    expect("6 GNSS rows" in err, f"not counted: {err.strip()}")
    dates = {r[2].split(",")[9] for r in recs if r[1] == "N" and r[2].startswith("$GPRMC")}
    expect(dates == {"020818"}, f"RMC dates {dates}")
    return err.strip().splitlines()[0][16:]


def case_can_gyro_nan(c, d):
    seg = load_segment(c)
    cv = seg["CAN/speed", "value"].copy()
    cv[10, 0] = np.nan
    seg["CAN/speed", "value"] = cv
    yv = seg["IMU/gyro", "value"].copy(order="F")
    yv[300, 1], yv[301, 1] = np.nan, 1e300
    seg["IMU/gyro", "value"] = yv
    recs, err = comma_ok(c, d, seg)
    expect("1 CAN rows" in err and "1 gyro rows" in err, f"not counted: {err.strip()}")
    G = [r for r in recs if r[1] == "G"]
    expect(len(G) == len([r for r in recs if r[1] == "A"]), "a G record lost")
    return err.strip().splitlines()[0][16:]


def case_shape_3d(c, d):
    seg = load_segment(c)
    v = seg["IMU/accelerometer", "value"]
    seg["IMU/accelerometer", "value"] = np.ascontiguousarray(v).reshape(len(v), 1, 3)
    return "exit 1: " + comma_error(c, d, seg, "IMU/accelerometer/value", "(6256, 1, 3)")


def case_shape_py2(c, d):
    clean = clean_comma(c, d)
    seg = load_segment(c)
    # C order (the real array is Fortran-ordered, whose first column the old reader's 1-D
    # misreading happened to get right)
    seg["IMU/accelerometer", "value"] = np.ascontiguousarray(seg["IMU/accelerometer", "value"])
    save_segment(d, seg)
    path = os.path.join(d, "processed_log", "IMU", "accelerometer", "value")
    raw = open(path, "rb").read()
    hlen = int.from_bytes(raw[8:10], "little")
    hdr = raw[10:10 + hlen].decode("latin1")
    old = "(%d, 3)," % len(seg["IMU/accelerometer", "t"])
    expect(old in hdr and hdr.endswith(" \n"), f"unexpected header {hdr!r}")
    hdr = hdr.replace(old, old.replace(",", "L,").replace(")L", "L)"))[:-2] + "\n"
    hdr = hdr[:-1].rstrip(" ") + " " * (hlen - len(hdr.rstrip(" \n")) - 1) + "\n"
    expect(len(hdr) == hlen and "L, 3L)" in hdr, f"patched header {hdr!r}")
    open(path, "wb").write(raw[:10] + hdr.encode("latin1") + raw[10 + hlen:])
    rc, err = c.run("import", "comma2k19", d, "-o", os.path.join(d, "py2.log"))
    expect(rc == 0, f"exit {rc}: {err.strip()[-300:]}")
    recs = read_log(os.path.join(d, "py2.log"))
    expect(recs == clean, "the import differs from the clean one's")
    return f"{hdr.strip()[:60]}...: the clean import's {len(recs)} records"


CASES = {
    "accel-span": case_accel_span, "accel-gap": case_accel_gap, "gnss-csv-far": case_gnss_csv_far,
    "gnss-csv-before": case_gnss_csv_before, "gnss-csv-huge": case_gnss_csv_huge,
    "gnss-csv-nan-row": case_gnss_csv_nan_row, "utc-glitch": case_utc_glitch,
    "gnss-csv-coarse": case_gnss_csv_coarse, "bad-date": case_bad_date, "bad-checksum": case_bad_checksum,
    "utc-malformed": case_utc_malformed, "long-line": case_long_line,
    "binary-line": case_binary_line, "unreadable": case_unreadable, "epoch-overrun": case_epoch_overrun, "cr-only": case_cr_only, "nmea-days": case_nmea_days,
    "imu-far": case_imu_far, "imu-backwards": case_imu_backwards, "gnss-before-t0": case_gnss_before_t0,
    "accel-nan": case_accel_nan, "gnss-nan": case_gnss_nan, "can-gyro-nan": case_can_gyro_nan,
    "shape-3d": case_shape_3d, "shape-py2": case_shape_py2,
}


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--oneaxis")
    ap.add_argument("--data")
    ap.add_argument("--work")
    ap.add_argument("--limits", action="store_true")
    ap.add_argument("--case", action="append")
    ap.add_argument("--list", action="store_true")
    a = ap.parse_args()
    if a.list:
        print("\n".join(CASES))
        return 0
    c = Ctx(a)
    passed = failed = 0
    for name in a.case or list(CASES):
        d = os.path.join(a.work, name)
        shutil.rmtree(d, ignore_errors=True)
        os.makedirs(d)
        c.maxrss_mb = 0.0
        try:
            msg = CASES[name](c, d)
            print(f"import-errors {name}: {msg} (peak RSS {c.maxrss_mb:.0f} MB) OK")
            passed += 1
        except Exception as e:  # a Fail, or the bad output not even readable
            print(f"import-errors {name}: FAIL ({type(e).__name__}: {e}) (peak RSS {c.maxrss_mb:.0f} MB)")
            failed += 1
    print(f"import-errors: {passed} passed, {failed} failed")
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main())

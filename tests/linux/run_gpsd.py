#!/usr/bin/python3
"""run_gpsd.py - gpsd beside oneaxis (issue 15 item 3), with the real daemon.

    run_gpsd.py --oneaxis BIN --work DIR

`oneaxis run` live on this machine: the GPS receiver on a pty (os.openpty, raw) fed a
simulated car-highway drive at speed (an epoch a second), the ADC from an IIO-shaped file
tree (its code every 100 ms), and `--gps-pty DIR/gpsd.pty`. Debian's gpsd reads that pty
(`gpsd -N -n -b -S PORT`: foreground, no wait for a client, read-only, a port of its own)
and `gpspipe -w -r` prints what gpsd makes of it: the raw sentences and the TPV reports.
Seconds 8..11 of the feed are an outage (the receiver says nothing), so oneaxis coasts.

Checked (counts and values, nothing timed):
  pass-through  the receiver's lines gpsd saw are the fed lines, byte for byte, in order;
  sentences     every $INRMC / $INVTG parses with pynmea2, checksum valid;
  TPV           each $INRMC with status A has a TPV at its time of day with its speed
                (knots x 0.514444, gpsd's 3 decimals), and that speed is the core's:
                the $POAX of the same tick on --nmea-out says the same within 0.003 m/s;
  coasting      $INRMC with mode E (dead reckoning) appear in the outage, gpsd reports
                them as TPVs with status 5 (DR), and their positions move.
Prints "run-gpsd: ..." and exits 0, or "run-gpsd: FAIL ..." and 1.
"""
import argparse
import json
import os
import re
import signal
import socket
import subprocess
import sys
import time

here = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.path.join(here, "..", "reliability"))
import run_record as rr  # noqa: E402  (the live-run harness: pty, IIO tree, feed)

import pynmea2  # noqa: E402

KNOT_MPS = 1852.0 / 3600.0


def fail(msg):
    print("run-gpsd: FAIL " + msg)
    sys.exit(1)


def free_port():
    s = socket.socket()
    s.bind(("127.0.0.1", 0))
    port = s.getsockname()[1]
    s.close()
    return port


def tod_ms(hhmmss):
    """'hhmmss[.ss]' -> ms of day."""
    h, m, s = int(hhmmss[0:2]), int(hhmmss[2:4]), float(hhmmss[4:])
    return int(round((h * 3600 + m * 60 + s) * 1000))


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--oneaxis", required=True)
    ap.add_argument("--work", required=True)
    a = ap.parse_args()
    for tool in ("gpsd", "gpspipe"):
        if subprocess.run(["sh", "-c", "command -v " + tool], stdout=subprocess.DEVNULL).returncode != 0:
            fail("%s missing (tools/deps.sh test installs gpsd and gpsd-clients)" % tool)
    work = a.work
    subprocess.run(["rm", "-rf", work], check=True)
    os.makedirs(work)
    log = os.path.join(work, "drive.log")
    subprocess.run([a.oneaxis, "simulate", "--scenario", "car-highway", "--skip", "100", "--seconds", "40",
                    "-o", log], check=True, stdout=subprocess.DEVNULL)
    drive = rr.Drive.__new__(rr.Drive)
    drive.log = log
    drive.epochs, drive.codes = [], []
    last_s = None
    for line in open(log):
        p = line.rstrip("\n").split(" ", 2)
        if len(p) == 3 and p[1] == "A":
            drive.codes.append(int(p[2].split()[1]))
        elif len(p) == 3 and p[1] == "N":
            sec = int(p[0]) // 1000000
            if sec != last_s:
                drive.epochs.append([])
                last_s = sec
            drive.epochs[-1].append(p[2])

    link = os.path.join(work, "gpsd.pty")
    live = rr.Live(a.oneaxis, work, "live", ["--gps-pty", link])
    live.start()
    port = free_port()
    gerr = open(os.path.join(work, "gpsd.err"), "w")
    gpsd = subprocess.Popen(["gpsd", "-N", "-n", "-b", "-S", str(port), "-F", os.path.join(work, "gpsd.sock"), link],
                            stderr=gerr)
    pipe_out = os.path.join(work, "gpspipe.out")
    pipe = None
    for _ in range(50):  # gpsd listening
        time.sleep(0.1)
        with socket.socket() as s:
            if s.connect_ex(("127.0.0.1", port)) == 0:
                break
    pipe = subprocess.Popen(["gpspipe", "-w", "-r", "localhost:%d" % port], stdout=open(pipe_out, "w"),
                            stderr=subprocess.DEVNULL)
    time.sleep(0.3)
    fed = []
    try:
        for k in range(160):  # 16 s: a new code every 100 ms, an epoch every second but 8..11
            s = k // 10
            if k % 10 == 0 and not (8 <= s < 12):
                for line in drive.epochs[s]:
                    live.send(line.encode() + b"\r\n")
                    fed.append(line)
            live.set_code(drive.codes[k])
            time.sleep(0.1)
        time.sleep(0.5)
    finally:
        rc = live.stop(signal.SIGTERM)
        pipe.send_signal(signal.SIGTERM)
        pipe.wait(timeout=10)
        gpsd.send_signal(signal.SIGTERM)
        gpsd.wait(timeout=10)
    summ, text = live.summary()
    print(text.strip())
    if rc != 0 or "gps_pty" not in summ:
        fail("oneaxis run exit %d, no gps_pty summary" % rc)
    fed_bytes = sum(len(l) + 2 for l in fed)
    if int(summ["uart"]["rx_bytes"]) != fed_bytes:
        fail("oneaxis received %s of the %d bytes fed to the receiver pty %s (lost before oneaxis)" %
             (summ["uart"]["rx_bytes"], fed_bytes, summ["uart"]["path"]))
    if os.path.lexists(link):
        fail("%s left behind after the run" % link)

    raw, tpv = [], []
    for line in open(pipe_out, errors="replace"):
        line = line.rstrip("\r\n")
        if line.startswith("{"):
            try:
                j = json.loads(line)
            except ValueError:
                continue
            if j.get("class") == "TPV":
                tpv.append(j)
        elif line.startswith("$"):
            raw.append(line)
    ours = [l for l in raw if l.startswith("$INRMC") or l.startswith("$INVTG")]
    theirs = [l for l in raw if not (l.startswith("$INRMC") or l.startswith("$INVTG"))]
    # pass-through: a contiguous run of the fed lines, byte for byte
    if len(theirs) < 10:
        fail("gpsd saw %d receiver lines" % len(theirs))
    try:
        at = fed.index(theirs[0])
    except ValueError:
        fail("a receiver line gpsd saw was never fed: %r" % theirs[0])
    if fed[at:at + len(theirs)] != theirs:
        fail("the receiver's lines reached gpsd changed or out of order")
    # our sentences
    rmc = []
    for l in ours:
        try:
            m = pynmea2.parse(l, check=True)
        except pynmea2.ParseError as e:
            fail("%r does not parse: %s" % (l, e))
        if l.startswith("$INRMC"):
            rmc.append((l, m))
    if len(rmc) < 8:
        fail("only %d $INRMC reached gpsd" % len(rmc))
    poax = {}
    for l in open(live.nmea, errors="replace"):
        f = l.split(",")
        if l.startswith("$POAX,") and f[1]:
            # a live core's UTC can step back a little when an epoch re-anchors it: a time may repeat
            poax.setdefault(tod_ms(f[1]), []).append(float(f[2]))
    tpv_by_ms = {}
    for j in tpv:
        t = j.get("time")
        if t and "speed" in j:
            hh, mm, ss = t[11:13], t[14:16], t[17:-1]
            tpv_by_ms.setdefault(tod_ms(hh + mm + "%06.3f" % float(ss)), []).append(j)
    matched, coast, coast_tpv, worst_core = 0, [], 0, 0.0
    for l, m in rmc:
        f = l.split("*")[0].split(",")
        if f[2] != "A" or not f[1]:
            continue
        ms = tod_ms(f[1])
        v = float(f[7]) * KNOT_MPS
        cores = poax.get(ms)
        if not cores:
            fail("no $POAX at %s for %s" % (f[1], l))
        err = min(abs(abs(c) - v) for c in cores)
        worst_core = max(worst_core, err)
        if err > 0.0035:  # knots to 2 decimals (+-0.0026 m/s) and $POAX to 3 (+-0.0005)
            fail("%s: %.4f m/s, the core's $POAX at that time says %s" % (l, v, cores))
        hits = [j for j in tpv_by_ms.get(ms, []) if abs(j["speed"] - v) <= 0.0015]
        if hits:
            matched += 1
        if f[12] == "E":
            coast.append((float(f[3]), float(f[5])))
            coast_tpv += any(j.get("status") == 5 for j in hits)
    a_rmc = sum(1 for l, _ in rmc if l.split(",")[2] == "A")
    if matched < a_rmc - 1:  # the last one may come after gpspipe stopped
        fail("%d of %d $INRMC have a TPV with their time and speed" % (matched, a_rmc))
    if len(coast) < 2 or coast_tpv < 2:
        fail("coasting: %d $INRMC with mode E, %d TPVs with status 5 (DR)" % (len(coast), coast_tpv))
    if len(set(coast)) < 2:
        fail("the dead-reckoned position does not move while coasting: %s" % coast)
    speeds = sorted({round(float(l.split(",")[7]) * KNOT_MPS, 2) for l, _ in rmc if l.split(",")[2] == "A"})
    print("run-gpsd: gpsd 3.22 read %d receiver lines unchanged and %d oneaxis sentences; %d of %d $INRMC "
          "came back as TPVs with their time and oneaxis' speed (%.2f..%.2f m/s, within %.4f m/s of $POAX), "
          "%d in the outage as dead reckoning (TPV status 5, the position moving)" %
          (len(theirs), len(ours), matched, a_rmc, speeds[0], speeds[-1], worst_core, coast_tpv))
    return 0


if __name__ == "__main__":
    try:
        sys.exit(main())
    except (rr.Fail, subprocess.SubprocessError, OSError) as e:
        fail("%s: %s" % (type(e).__name__, e))

#!/usr/bin/python3
"""check_fault_log.py - what `oneaxis fault` wrote, read back with pynmea2 against the clean log.

    check_fault_log.py --oneaxis BIN --work DIR CLEAN_LOG

For the kinds that rewrite sentences (fix-lost, spike, time-back, midnight, receiver-reset)
every N record of the output must parse with pynmea2 with a valid checksum, and carry exactly
the change the kind promises, compared record by record with the clean log:
  fix-lost 60:30     GGA quality 0 and RMC status V inside 60..90 s, untouched outside;
  spike 60           one epoch's PGRMV horizontal speed and RMC speed 20 m/s above the clean one;
  time-back 60:10    every GGA/RMC UTC from 60 s on 10 s earlier;
  midnight 200       the first epoch at or after 200 s reads 00:00:00, RMC date one day later after it;
  receiver-reset 60:5  no N record in 60..65 s, no fix in 65..75 s;
and the byte kinds keep the record count arithmetic: corrupt writes U records, adc-gap drops
20 A records, adc-dup adds 20, adc-rail rewrites 50 codes to 4095.
Prints "check-fault-log: N checks, 0 problems" and exits 0 only without problems.
"""
import argparse
import datetime
import os
import subprocess
import sys

import pynmea2

KNOTS = 3600.0 / 1852.0


def records(path):
    out = []
    with open(path) as f:
        for line in f:
            if line.startswith("#") or not line.strip():
                continue
            t, typ, body = line.rstrip("\n").split(" ", 2)
            out.append((int(t), typ, body))
    return out


def nmea(recs):
    return [(t, pynmea2.parse(b, check=True)) for t, typ, b in recs if typ == "N"]


def utc_s(msg):
    ts = msg.timestamp
    return ts.hour * 3600 + ts.minute * 60 + ts.second


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--oneaxis", required=True)
    ap.add_argument("--work", required=True)
    ap.add_argument("clean")
    a = ap.parse_args()
    os.makedirs(a.work, exist_ok=True)
    clean = records(a.clean)
    clean_n = nmea(clean)
    problems, checks = [], 0

    def fault(kind):
        out = os.path.join(a.work, kind.replace(":", "_") + ".log")
        subprocess.run([a.oneaxis, "fault", "--kind", kind, a.clean, out], check=True, stderr=subprocess.DEVNULL)
        return records(out)

    def expect(cond, msg):
        nonlocal checks
        checks += 1
        if not cond and len(problems) < 20:
            problems.append(msg)

    # fix-lost
    got = nmea(fault("fix-lost:60:30"))
    expect(len(got) == len(clean_n), "fix-lost: %d sentences, clean %d" % (len(got), len(clean_n)))
    for (t, m), (_, c) in zip(got, clean_n):
        inside = 60e6 <= t < 90e6
        if m.sentence_type == "GGA":
            expect(m.gps_qual == (0 if inside else c.gps_qual), "fix-lost: GGA at %d us quality %s" % (t, m.gps_qual))
        elif m.sentence_type == "RMC":
            expect(m.status == ("V" if inside else c.status), "fix-lost: RMC at %d us status %s" % (t, m.status))
        else:
            expect(str(m) == str(c), "fix-lost: %s at %d us changed" % (m.sentence_type, t))

    # spike: the first epoch at or after 60 s
    got = nmea(fault("spike:60"))
    t_epoch = next(t for t, m in clean_n if t >= 60e6 and m.sentence_type in ("GGA", "RMC"))
    spiked = 0
    for (t, m), (_, c) in zip(got, clean_n):
        inside = t_epoch <= t < t_epoch + 1e6
        if m.sentence_type == "RMC":
            want = float(c.spd_over_grnd) + (20.0 * KNOTS if inside else 0.0)
            expect(abs(float(m.spd_over_grnd) - want) <= 0.051, "spike: RMC at %d us %s kn, want %.2f" % (
                t, m.spd_over_grnd, want))
            spiked += inside
        elif m.sentence_type == "GRMV":
            h = lambda s: (float(s.data[1]) ** 2 + float(s.data[2]) ** 2) ** 0.5  # noqa: E731
            want = h(c) + (20.0 if inside else 0.0)
            expect(abs(h(m) - want) <= 0.1, "spike: PGRMV at %d us %.2f m/s, want %.2f" % (t, h(m), want))
            spiked += inside
    expect(spiked == 2, "spike: %d sentences in the epoch, want RMC + PGRMV" % spiked)

    # time-back
    got = nmea(fault("time-back:60:10"))
    for (t, m), (_, c) in zip(got, clean_n):
        if m.sentence_type in ("GGA", "RMC"):
            want = (utc_s(c) - (10 if t >= 60e6 else 0)) % 86400
            expect(utc_s(m) == want, "time-back: %s at %d us UTC %d, want %d" % (m.sentence_type, t, utc_s(m), want))

    # midnight
    got = nmea(fault("midnight:200"))
    t_mid = next(t for t, m in clean_n if t >= 200e6 and m.sentence_type in ("GGA", "RMC"))
    delta = 86400 - utc_s(next(m for t, m in clean_n if t == t_mid))
    for (t, m), (_, c) in zip(got, clean_n):
        if m.sentence_type in ("GGA", "RMC"):
            want = (utc_s(c) + delta) % 86400
            expect(utc_s(m) == want, "midnight: %s at %d us UTC %d, want %d" % (m.sentence_type, t, utc_s(m), want))
            if t == t_mid:
                expect(utc_s(m) == 0, "midnight: epoch at %d us reads %d, not 00:00:00" % (t, utc_s(m)))
        if m.sentence_type == "RMC":
            day = datetime.timedelta(days=1 if t >= t_mid else 0)
            expect(m.datestamp == c.datestamp + day, "midnight: RMC at %d us date %s" % (t, m.datestamp))

    # receiver-reset
    got = nmea(fault("receiver-reset:60:5"))
    expect(not any(60e6 <= t < 65e6 for t, _ in got), "receiver-reset: sentences in the silent 5 s")
    for t, m in got:
        if 65e6 <= t < 75e6 and m.sentence_type == "GGA":
            expect(m.gps_qual == 0, "receiver-reset: GGA at %d us quality %s" % (t, m.gps_qual))
        if 65e6 <= t < 75e6 and m.sentence_type == "RMC":
            expect(m.status == "V", "receiver-reset: RMC at %d us status %s" % (t, m.status))

    # the ADC and byte kinds
    n_a = sum(1 for r in clean if r[1] == "A")
    got = fault("adc-gap:60:2")
    expect(sum(1 for r in got if r[1] == "A") == n_a - 20, "adc-gap: not 20 A records fewer")
    got = fault("adc-dup:60:2")
    expect(sum(1 for r in got if r[1] == "A") == n_a + 20, "adc-dup: not 20 A records more")
    got = fault("adc-rail:60:5")
    railed = sum(1 for r in got if r[1] == "A" and r[2].split()[1] == "4095")
    expect(railed >= 50, "adc-rail: %d codes at 4095, want >= 50" % railed)
    got = fault("corrupt")
    u = sum(1 for r in got if r[1] == "U")
    expect(u > 0 and u + sum(1 for r in got if r[1] == "N") == len(clean_n), "corrupt: N + U records != clean N")
    for t, typ, body in got:
        if typ == "U":
            expect(1 <= len(body) // 2 <= 256 and len(body) % 2 == 0, "corrupt: U record at %d us malformed" % t)

    for p in problems:
        print("  " + p)
    print("check-fault-log: %d checks, %d problems" % (checks, len(problems)))
    return 1 if problems else 0


if __name__ == "__main__":
    sys.exit(main())

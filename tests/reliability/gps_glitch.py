#!/usr/bin/python3
"""gps_glitch.py - one implausible GPS sentence must cost one epoch, not the drive (issue 14, 1-2).

    gps_glitch.py --oneaxis BIN --work DIR --clean LOG [--case NAME]... [--list]

LOG is the clean car-highway drive (400 s, seed 1: the reliability.simulate fixture). Each
case writes a copy with one checksum-valid but implausible sentence (or a shifted clock, or
`oneaxis fault`), replays it with --json and its text summary, and checks, against the clean
replay:
  epochs   the GPS epochs applied, at most LOST fewer than the clean drive's;
  error    the worst speed error vs the truth at most the clean drive's + 1 m/s;
  counted  the core's counter for the refusal (core.gps_time_refused, gps_speed_refused,
           gps_accel_refused, sentences_rejected in the JSON) at least 1, and the summary line;
  sane     |speed| and |bias| within 100 m/s and 10 m/s^2 at every sample (CSV).

Cases (issue 14's repros):
  utc-ahead      an RMC 1 h ahead of the real time at 100 s (the epoch before it, +3600 s)
  gga-midnight   the drive's clock moved to 15:00:00; a lone $GPGGA,000000,,,,,0,00,,,M,,M,,*66
                 at 100.95 s (a receiver's empty start-up sentence: 9 h "ahead")
  utc-back       `oneaxis fault --kind time-back:100:3600`: from 100 s on every UTC is 1 h
                 earlier (a clock stepped back for good): one epoch lost, then the new line
  pgrmv-huge     the PGRMV of the epoch at 100 s replaced by $PGRMV,100000,100000,0 (refused by
                 the parser since issue 14 item 4: counted in core.sentences_rejected)
  rmc-fast       the RMC speed of the epoch at 100 s set to 300 kn (154 m/s; PGRMV kept)
  spike          `oneaxis fault --kind spike:100`: +20 m/s in one epoch, 20 m/s^2 implied

Prints "gps-glitch CASE: ... OK|FAIL (...)" per case and "gps-glitch: N passed, M failed".
"""
import argparse
import csv
import json
import os
import subprocess
import sys

DAY_S = 86400


def run(cmd):
    p = subprocess.run(cmd, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    if p.returncode != 0:
        raise RuntimeError("%s: exit %d: %s" % (" ".join(cmd), p.returncode, p.stderr.strip()[-400:]))
    return p.stdout


def checksum(body):
    c = 0
    for ch in body:
        c ^= ord(ch)
    return "%02X" % c


def sentence(body):
    return "$%s*%s" % (body, checksum(body))


def read_log(path):
    with open(path) as f:
        return f.read().splitlines()


def write_log(path, lines):
    with open(path, "w") as f:
        f.write("\n".join(lines) + "\n")


def stamp(line):
    head = line.split(" ", 1)[0]
    return int(head) if head.isdigit() else None


def nmea_of(line):
    """(stamp_us, fields) of an N record, else None."""
    parts = line.split(" ", 2)
    if len(parts) < 3 or parts[1] != "N" or not parts[2].startswith("$"):
        return None
    body = parts[2][1:].split("*", 1)[0]
    return int(parts[0]), body.split(",")


def insert_at(lines, t_us, text):
    """The N record `text` at t_us, before the first record stamped at or after it."""
    for i, line in enumerate(lines):
        s = stamp(line)
        if s is not None and s >= t_us:
            return lines[:i] + ["%d N %s" % (t_us, text)] + lines[i:]
    return lines + ["%d N %s" % (t_us, text)]


def hhmmss_shift(field, shift_s):
    h, m, s = int(field[0:2]), int(field[2:4]), int(field[4:6])
    t = (h * 3600 + m * 60 + s + shift_s) % DAY_S
    return "%02d%02d%02d" % (t // 3600, t // 60 % 60, t % 60) + field[6:]


def last_before(lines, t_us, kind):
    """Index and fields of the last `kind` sentence (GPRMC, PGRMV, ...) stamped before t_us."""
    found = None
    for i, line in enumerate(lines):
        n = nmea_of(line)
        if n is None:
            continue
        if n[0] >= t_us:
            break
        if n[1][0] == kind:
            found = (i, n[1])
    return found


def case_utc_ahead(lines, work):
    i, f = last_before(lines, 100000000, "GPRMC")
    f = list(f)
    f[1] = hhmmss_shift(f[1], 3600)
    return insert_at(lines, 100000000, sentence(",".join(f)))


def case_gga_midnight(lines, work):
    # the drive's first UTC (03:20:00 in car-highway) moved to 15:00:00
    first = None
    for line in lines:
        n = nmea_of(line)
        if n is not None and n[1][0] in ("GPGGA", "GPRMC"):
            h, m, s = int(n[1][1][0:2]), int(n[1][1][2:4]), int(n[1][1][4:6])
            first = h * 3600 + m * 60 + s
            break
    shift = (15 * 3600 - first) % DAY_S
    out = []
    for line in lines:
        n = nmea_of(line)
        if n is not None and n[1][0] in ("GPGGA", "GPRMC") and n[1][1]:
            f = list(n[1])
            f[1] = hhmmss_shift(f[1], shift)
            line = "%d N %s" % (n[0], sentence(",".join(f)))
        out.append(line)
    return insert_at(out, 100950000, "$GPGGA,000000,,,,,0,00,,,M,,M,,*66")


def case_replace(kind, make):
    def f(lines, work):
        i, fields = last_before(lines, 100000000, kind)
        out = list(lines)
        out[i] = "%d N %s" % (stamp(lines[i]), sentence(",".join(make(list(fields)))))
        return out
    return f


def rmc_fast(f):
    f[7] = "300.0"
    return f


# name, how, counter that must rise, epochs the fix may cost at most
CASES = [
    ("utc-ahead", case_utc_ahead, "gps_time_refused", 1),
    ("gga-midnight", case_gga_midnight, "gps_time_refused", 1),
    ("utc-back", "time-back:100:3600", "gps_time_refused", 2),
    # since issue 14 item 4 the parser refuses a PGRMV field of 1000 m/s and more (out_of_range):
    # the sentence is counted in core.sentences_rejected and never reaches the aligner's limit
    ("pgrmv-huge", case_replace("PGRMV", lambda f: ["PGRMV", "100000", "100000", "0"]), "sentences_rejected", 1),
    ("rmc-fast", case_replace("GPRMC", rmc_fast), "gps_speed_refused", 0),
    ("spike", "spike:100", "gps_accel_refused", 1),
]

SUMMARY_LINE = "GPS refused as implausible"


def replay(oneaxis, log, csv_path):
    fig = json.loads(run([oneaxis, "replay", log, "--json", "--quiet", "--csv", csv_path]))
    text = run([oneaxis, "replay", log])
    return fig, text


def sane(csv_path):
    worst_v, worst_b = 0.0, 0.0
    with open(csv_path) as f:
        for r in csv.DictReader(f):
            worst_v = max(worst_v, abs(float(r["speed_mps"])))
            worst_b = max(worst_b, abs(float(r["bias_mps2"])))
    return worst_v, worst_b


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--oneaxis")
    ap.add_argument("--work")
    ap.add_argument("--clean")
    ap.add_argument("--case", action="append")
    ap.add_argument("--list", action="store_true")
    args = ap.parse_args()
    if args.list:
        for c in CASES:
            print(c[0])
        return 0
    if not (args.oneaxis and args.work and args.clean):
        ap.error("--oneaxis, --work and --clean are required")
    os.makedirs(args.work, exist_ok=True)
    tag = "%d" % os.getpid()  # parallel ctests share DIR
    clean_fig, _ = replay(args.oneaxis, args.clean, os.path.join(args.work, "clean-%s.csv" % tag))
    print("gps-glitch clean: epochs=%d v_err_max=%.2f m/s" % (clean_fig["epochs"], clean_fig["v_err_max_mps"]))
    wanted = args.case or [c[0] for c in CASES]
    unknown = set(wanted) - {c[0] for c in CASES}
    if unknown:
        print("gps_glitch.py: unknown case(s) %s" % ", ".join(sorted(unknown)), file=sys.stderr)
        return 2
    passed = failed = 0
    lines = read_log(args.clean)
    for name, how, counter, lost in CASES:
        if name not in wanted:
            continue
        log = os.path.join(args.work, name + ".log")
        if isinstance(how, str):
            run([args.oneaxis, "fault", "--kind", how, args.clean, log])
        else:
            write_log(log, how(lines, args.work))
        csv_path = os.path.join(args.work, "%s-%s.csv" % (name, tag))
        fig, text = replay(args.oneaxis, log, csv_path)
        core = fig["core"]
        n = core.get(counter, 0)
        v_max, b_max = sane(csv_path)
        problems = []
        if fig["epochs"] < clean_fig["epochs"] - lost:
            problems.append("%d epochs applied, the clean drive %d (at most %d may be lost)" % (
                fig["epochs"], clean_fig["epochs"], lost))
        if fig["v_err_max_mps"] > clean_fig["v_err_max_mps"] + 1.0:
            problems.append("speed error max %.2f m/s, the clean drive %.2f" % (
                fig["v_err_max_mps"], clean_fig["v_err_max_mps"]))
        if n < 1:
            problems.append("core.%s=%d (the refusal not counted)" % (counter, n))
        if SUMMARY_LINE not in text:
            problems.append("the replay summary has no '%s' line" % SUMMARY_LINE)
        if v_max > 100.0 or b_max > 10.0:
            problems.append("|speed| up to %.1f m/s, |bias| up to %.1f m/s^2" % (v_max, b_max))
        ok = not problems
        passed += ok
        failed += not ok
        print("gps-glitch %s: epochs=%d v_err_max=%.2f m/s speed_max=%.1f m/s bias_max=%.2f m/s^2 %s=%d "
              "gps_rejected=%d: %s" % (name, fig["epochs"], fig["v_err_max_mps"], v_max, b_max, counter, n,
                                       core["gps_rejected"], "OK" if ok else "FAIL (" + "; ".join(problems) + ")"))
    print("gps-glitch: %d passed, %d failed" % (passed, failed))
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main())

#!/usr/bin/python3
"""Issue 14 item 4 through the CLI, and beside gpsd: what a sentence means.

`oneaxis nmea FILE --json --epochs` (the firmware's line reader, parser and aligner) on
generated sentences, and Debian's gpsdecode (gpsd 3.22) on the same ones:

  fix      GGA quality 0..9 and RMC 'A' with each NMEA 2.3 mode letter, each for two seconds:
           ours fix_valid 1 only for GGA 1..5 and RMC A/D/F/P/R (counted align.fix_not_gnss
           otherwise, 0 for GGA 0); gpsd's TPV status for the same cycle: where gpsd says
           dead reckoning (5), manual/surveyed (7) or simulated (8) we must refuse, where it
           says DGPS (2), RTK (3, 4) or PPS (9) we must accept; a quality or mode gpsdecode
           reports with no status is printed, decided by the NMEA meaning (9, M, N, S, V: no fix)
  dates    310299, 290223, 310426, 000000 out_of_range; 290224, 290200 taken (gpsd normalises
           290223 to 2023-03-01 and prints 310299 as some other day: printed, not followed)
  leap     235960.00 taken and printed 23:59:60.000 (was 24:00:00.000); 123460 out_of_range
  speeds   PGRMV 100000 and VTG 10000 kn out_of_range (was: 46 340.95 m/s saturated)
  cr-end   a file whose last line ends with a CR alone: counted line_rejected.bare_cr (was
           dropped uncounted)
The last line is "nmea-meaning: N passed, M failed".
"""
import argparse
import json
import os
import subprocess
import sys


def ck(body):
    c = 0
    for ch in body:
        c ^= ord(ch)
    return "$%s*%02X" % (body, c)


def gga(second, q):
    return ck("GPGGA,1200%02d.00,2259.80000,N,12013.10000,E,%d,08,1.0,40.0,M,17.0,M,," % (second, q))


def rmc(second, mode, date="170626", hhmmss=None):
    t = hhmmss or "1200%02d.00" % second
    return ck("GPRMC,%s,A,2259.80000,N,12013.10000,E,10.0,63.0,%s,,,%s" % (t, date, mode))


def ours(oneaxis, work, name, lines, ending="\r\n", last=""):
    path = os.path.join(work, name + ".nmea")
    with open(path, "w", newline="") as f:
        f.write(ending.join(lines) + ending + last)
    out = subprocess.run([oneaxis, "nmea", path, "--json", "--epochs"], capture_output=True, text=True)
    if out.returncode != 0:
        raise RuntimeError("oneaxis nmea %s: exit %d: %s" % (path, out.returncode, out.stderr))
    return [json.loads(l) for l in out.stdout.splitlines()]


def gpsd_status(lines):
    """gpsdecode -j: the status of the last TPV (None: no status key, i.e. a plain fix or none)."""
    out = subprocess.run(["gpsdecode", "-j"], input="".join(l + "\r\n" for l in lines), capture_output=True,
                         text=True)
    tpv = [json.loads(l) for l in out.stdout.splitlines() if '"TPV"' in l]
    return (tpv[-1].get("status"), tpv[-1].get("time")) if tpv else ("no TPV", None)


GPSD_REFUSE = {5: "dead reckoning", 7: "manual/surveyed", 8: "simulated"}
GPSD_ACCEPT = {2: "DGPS", 3: "RTK fixed", 4: "RTK float", 9: "PPS"}


def case_fix(args):
    ok = True
    for kind, items in (("gga", range(10)), ("rmc", "ADEFMNPRSV")):
        for v in items:
            if kind == "gga":
                seq = [gga(0, v), gga(1, v), gga(2, 1)]
                want = 1 <= v <= 5
            else:
                seq = [rmc(0, v), rmc(1, v), rmc(2, "A")]
                want = v not in "EMNSV"
            rec = ours(args.oneaxis, args.work, "fix-%s-%s" % (kind, v), seq)
            epochs = [r for r in rec if r["class"] == "epoch"]
            counters = [r for r in rec if r["class"] == "counters"][0]
            got = epochs[0]["fix_valid"] if epochs else None
            status, _ = gpsd_status(seq[:2] + [seq[1]])
            verdict = "ok"
            if got != int(want):
                verdict = "FAIL (ours %s, want %s)" % (got, int(want))
            elif status in GPSD_REFUSE and want:
                verdict = "FAIL (gpsd says %s)" % GPSD_REFUSE[status]
            elif status in GPSD_ACCEPT and not want:
                verdict = "FAIL (gpsd says %s)" % GPSD_ACCEPT[status]
            not_gnss = counters["align"]["fix_not_gnss"]
            if not want and (kind == "rmc" or v > 0) and not_gnss < 1:
                verdict = "FAIL (not counted in fix_not_gnss)"
            gpsd_said = GPSD_REFUSE.get(status) or GPSD_ACCEPT.get(status) or "no status: %s" % (
                "NMEA: no fix" if not want else "a GNSS fix")
            print("  %s %s: ours fix_valid=%s fix_not_gnss=%d, gpsd status=%s (%s): %s" % (
                kind, v, got, not_gnss, status, gpsd_said, verdict))
            ok = ok and verdict == "ok"
    return ok


def sentences_of(rec):
    return [r for r in rec if r["class"] == "sentence"]


def case_dates(args):
    bad = ["310299", "290223", "310426", "000000"]
    good = ["290224", "290200"]
    seq = [rmc(i, "A", d) for i, d in enumerate(bad + good)]
    rec = sentences_of(ours(args.oneaxis, args.work, "dates", seq))
    ok = True
    for d, r in zip(bad + good, rec):
        want_err = d in bad
        got_err = r.get("error")
        g, t = gpsd_status([rmc(0, "A", d), rmc(1, "A", d)])
        verdict = "ok" if (got_err == "out_of_range") == want_err else "FAIL"
        print("  %s: ours %s, gpsd time %s: %s" % (d, got_err or "date " + r.get("date", "?"), t, verdict))
        ok = ok and verdict == "ok"
    return ok


def case_leap(args):
    seq = [rmc(0, "A", "311216", "235959.00"), rmc(0, "A", "311216", "235960.00"),
           rmc(0, "A", "311216", "123460.00")]
    rec = sentences_of(ours(args.oneaxis, args.work, "leap", seq))
    leap_ok = rec[1].get("utc") == "23:59:60.000" and rec[1].get("utc_ms") == 86400000
    other_ok = rec[2].get("error") == "out_of_range"
    _, t = gpsd_status(seq[:2] + [seq[1]])
    print("  235960.00: ours %s (%s), gpsd time %s; 123460.00: ours %s" % (
        rec[1].get("utc"), rec[1].get("utc_ms"), t, rec[2].get("error")))
    return leap_ok and other_ok


def case_speeds(args):
    seq = [ck("PGRMV,100000,100000,0"), ck("PGRMV,999.9,-999.9,0"), ck("GPVTG,63.0,T,,M,10000,N,,K,A")]
    rec = sentences_of(ours(args.oneaxis, args.work, "speeds", seq))
    got = [r.get("error") for r in rec]
    print("  PGRMV 100000: %s; PGRMV 999.9: %s; VTG 10000 kn: %s" % (got[0], got[1] or "parsed", got[2]))
    return got == ["out_of_range", None, "out_of_range"]


def case_cr_end(args):
    rec = ours(args.oneaxis, args.work, "cr-end", [gga(0, 1)], last=gga(1, 1) + "\r")
    counters = [r for r in rec if r["class"] == "counters"][0]
    rejects = [r for r in rec if r["class"] == "reject"]
    bare_cr = counters["line_rejected"]["bare_cr"]
    print("  sentences=%d bare_cr=%d lines=%d reject records=%s" % (
        counters["sentences"], bare_cr, counters["lines"], [r["reason"] for r in rejects]))
    return counters["sentences"] == 1 and bare_cr == 1 and counters["lines"] == 2


CASES = {"fix": case_fix, "dates": case_dates, "leap": case_leap, "speeds": case_speeds, "cr-end": case_cr_end}


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--oneaxis", required=True)
    ap.add_argument("--work", required=True)
    args = ap.parse_args()
    os.makedirs(args.work, exist_ok=True)
    if subprocess.run(["sh", "-c", "command -v gpsdecode"], capture_output=True).returncode != 0:
        print("nmea_meaning.py: gpsdecode not found (Debian gpsd-clients, tools/deps.sh test)", file=sys.stderr)
        return 2
    passed = failed = 0
    for name, fn in CASES.items():
        print("case %s" % name)
        try:
            ok = fn(args)
        except (RuntimeError, IndexError, KeyError) as e:
            print("  FAIL: %r" % (e,))
            ok = False
        print("  %s" % ("ok" if ok else "FAILED"))
        passed += ok
        failed += not ok
    print("nmea-meaning: %d passed, %d failed" % (passed, failed))
    return 0 if failed == 0 else 1


if __name__ == "__main__":
    sys.exit(main())

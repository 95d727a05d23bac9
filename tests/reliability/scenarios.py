#!/usr/bin/python3
"""scenarios.py - fault scenarios through the whole core (issue 8), one row each.

    scenarios.py --oneaxis BIN --work DIR [--scenario NAME]... [--table] [--markdown]

For each scenario: `oneaxis simulate` (car-highway, 400 s, seed 1; cached in DIR),
`oneaxis fault`, `oneaxis replay --json --csv --nmea-out --candump`, then checks, all from
what the core put out:
  bound    speed error |speed - truth| at most the scenario's bound (derivation below and in
           docs/reliability.md), over the evaluated part of the drive;
  flags    the status flags the fault must raise, in all three outputs: the per-sample status
           (replay CSV), the $POAX status field (parsed by pynmea2) and Motion_Status of the CAN
           frame 0x300 (decoded by canmatrix from docs/can/oneaxis.dbc);
  recover  seconds from the end of a GPS fault until GPS_VALID is back and the speed error
           stays within 1 m/s for 10 s (at most RECOVER_MAX_S);
  rate     one $POAX sentence and one 0x300/0x301 frame per 0.1 s of log time, no tick lost
           (the tick of the last solution = samples of the clean drive), and
           tests/output/can_decode.py reports counter_gaps=0 crc_errors=0 over the candump.

Bounds. Outside GPS faults the estimator must do as well as on the clean drive: bound =
E_clean + 1 m/s, E_clean the clean replay's worst speed error (the highway's bias steps of
2.54 m/s^2 cost up to a window of dead reckoning even without faults). In a GPS fault from t0
to t1 the core dead-reckons with the bias it had at t0, so the error can grow by at most
integral_t0^t (b_est(t0) - b_true(s)) ds (the truth's bias is in the log); bound = |e(t0)| +
that integral + 1 m/s (accelerometer noise, 0.1 s quantisation of the steps) + E_clean after t1
(a bias step seen late is relearned like on the clean drive). An ADC rail of R s adds the rail
acceleration minus the true one times R.

Prints one line per scenario "reliability NAME: ... OK|FAIL (...)"; --table adds the table
(--markdown for docs/reliability.md). Exit 1 if any scenario fails.
"""
import argparse
import csv
import json
import os
import subprocess
import sys

import pynmea2

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(os.path.dirname(HERE))
DBC = os.path.join(ROOT, "docs", "can", "oneaxis.dbc")
CAN_DECODE = os.path.join(ROOT, "tests", "output", "can_decode.py")

GPS_VALID, COASTING, UNCONV, SATURATED, COV_REINIT, RESET, GPS_REJECTED, INPUT_FAULT = (1 << i for i in range(8))
FLAG_NAMES = {GPS_VALID: "GPS_VALID", COASTING: "COASTING", UNCONV: "BIAS_UNCONVERGED", SATURATED: "SATURATED",
              COV_REINIT: "COV_REINIT", RESET: "RESET", GPS_REJECTED: "GPS_REJECTED", INPUT_FAULT: "INPUT_FAULT"}
MARGIN_MPS = 1.0
SPIKE_MPS = 20.0  # lib_fault.c FAULT_SPIKE_MPS
RECOVER_ERR_MPS = 1.0
RECOVER_HOLD_S = 10.0
RECOVER_MAX_S = 30.0
COAST_AFTER_S = 3.5  # GPS_VALID holds 2 epochs after the last one applied, plus a sample

# name, fault kinds, GPS fault window (t0, t1) or None, the flag the fault must raise, and
# where: (from, to, "all") every sample whose tick lies in from..to s carries it, (.., "any")
# at least one does (a rejected line raises INPUT_FAULT on the next solution only)
SCENARIOS = [
    ("outage-10", ["outage:60:10"], (60, 70), COASTING, (60 + COAST_AFTER_S, 70, "all")),
    ("outage-30", ["outage:60:30"], (60, 90), COASTING, (60 + COAST_AFTER_S, 90, "all")),
    ("outage-60", ["outage:60:60"], (60, 120), COASTING, (60 + COAST_AFTER_S, 120, "all")),
    ("outage-300", ["outage:60:300"], (60, 360), COASTING, (60 + COAST_AFTER_S, 360, "all")),
    ("fix-lost", ["fix-lost:60:30"], (60, 90), COASTING, (60 + COAST_AFTER_S, 90, "all")),
    ("corrupt", ["corrupt"], None, INPUT_FAULT, (0, 400, "any")),
    ("drop-lf", ["drop-lf:60:30"], None, INPUT_FAULT, (60, 92, "any")),
    ("overrun", ["overrun:60:0.5"], None, INPUT_FAULT, (60, 64, "any")),
    ("adc-gap", ["adc-gap:60:2"], None, INPUT_FAULT, (60, 62, "all")),
    ("adc-dup", ["adc-dup:60:2"], None, INPUT_FAULT, (60, 62.1, "any")),
    ("adc-rail", ["adc-rail:60:5"], None, INPUT_FAULT, (60, 65, "all")),
    # issue 14: the 20 m/s spike in one epoch implies 20 m/s^2, over oa_align's accel_max
    # (15 m/s^2): refused when its epoch closes (the next second, 62 s), counted, GPS_REJECTED
    ("spike", ["spike:60"], None, GPS_REJECTED, (60, 64, "any")),
    # issue 14: the step back is held for one epoch, then the next second confirms it (before:
    # every epoch refused until the clock caught up, 10 s of coasting)
    ("time-back", ["time-back:60:10"], (60, 62), GPS_REJECTED, (60, 62, "any")),
    ("midnight", ["midnight:200"], None, GPS_VALID, (10, 400, "all")),
    ("receiver-reset", ["receiver-reset:60:5"], (60, 75), COASTING, (60 + COAST_AFTER_S, 75, "all")),
    ("combined", ["corrupt", "adc-gap:100:1", "outage:250:30"], (250, 280), COASTING,
     (250 + COAST_AFTER_S, 280, "all")),
]


def run(cmd, **kw):
    p = subprocess.run(cmd, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True, **kw)
    if p.returncode != 0:
        raise RuntimeError("%s: exit %d: %s" % (" ".join(cmd), p.returncode, p.stderr.strip()[-500:]))
    return p


def read_csv(path):
    rows = []
    with open(path) as f:
        for r in csv.DictReader(f):
            rows.append(dict(t=float(r["t_s"]), tick=int(r["tick"]), speed=float(r["speed_mps"]),
                             bias=float(r["bias_mps2"]), status=int(r["status"]),
                             truth=float(r["truth_speed_mps"]), truth_bias=float(r["truth_bias_mps2"])))
    return rows


def poax_status(path):
    """Status of every $POAX sentence, parsed by pynmea2 (checksum checked)."""
    out = []
    with open(path, errors="replace") as f:
        for line in f:
            line = line.strip()
            if not line.startswith("$POAX,"):
                continue
            msg = pynmea2.parse(line, check=True)
            out.append(int(msg.data[6], 16))  # data[0] is the sub-type after "POAX"
    return out


def can_motion_status(path):
    """Motion_Status of every 0x300 frame and the count of 0x301 frames, decoded by canmatrix."""
    import logging
    logging.getLogger("canmatrix").setLevel(logging.ERROR)
    import can
    import canmatrix.formats
    db = canmatrix.formats.loadp_flat(DBC)
    motion = db.frame_by_id(canmatrix.ArbitrationId(0x300, extended=False))
    status, distance = [], 0
    with open(path) as f:
        for msg in can.CanutilsLogReader(f):
            if msg.arbitration_id == 0x300 and not msg.is_extended_id:
                status.append(int(motion.decode(bytes(msg.data))["Motion_Status"].raw_value))
            elif msg.arbitration_id == 0x301:
                distance += 1
    return status, distance


def simulate(args, scenario):
    path = os.path.join(args.work, scenario + ".log")
    if not os.path.exists(path):
        run([args.oneaxis, "simulate", "--scenario", scenario, "--seed", "1", "-o", path + ".tmp"])
        os.replace(path + ".tmp", path)
    return path


def replay(args, log, tag):
    base = os.path.join(args.work, tag)
    p = run([args.oneaxis, "replay", log, "--json", "--quiet", "--csv", base + ".csv",
             "--nmea-out", base + ".nmea", "--candump", base + ".can"])
    return json.loads(p.stdout), base


def clean_figures(args, log):
    fig, base = replay(args, log, "clean-%d" % os.getpid())  # parallel ctests share DIR
    rows = read_csv(base + ".csv")
    ev = [r for r in rows if r["t"] >= fig["eval_from_s"]]
    return dict(fig=fig, rows=rows, err_max=max(abs(r["speed"] - r["truth"]) for r in ev), samples=len(rows))


def bound_for(rows, clean, gps_window, rail_s, spike_mps):
    """Per-sample bound (a function of t) on |speed - truth|."""
    e_clean = clean["err_max"]
    if gps_window is None:
        # a velocity spike that passed oa_align's acceleration limit would enter the window
        # fit at full weight (oa_nav's innovation gate is off by default): up to spike_mps off
        extra = spike_mps
        if rail_s:
            # rail: full scale reads +2.5 V / 0.392 V/(m/s^2) = 6.38 m/s^2 above the zero-g code
            # (oa_accel defaults), the true acceleration is within +-3 m/s^2 on the highway
            extra = (6.38 + 3.0) * rail_s
        return lambda t: e_clean + MARGIN_MPS + extra
    t0, t1 = gps_window
    at0 = [r for r in rows if r["t"] <= t0][-1]
    e0 = abs(at0["speed"] - at0["truth"])
    b0 = at0["bias"]
    # integral of (b_est(t0) - b_true) over the fault, sample by sample (0.1 s)
    growth, acc = {}, 0.0
    for r in rows:
        if t0 < r["t"] <= t1:
            acc += abs(b0 - r["truth_bias"]) * 0.1
        growth[r["tick"]] = acc
    worst = acc

    def bound(t):
        if t < t0:
            return e_clean + MARGIN_MPS
        if t <= t1:
            return e0 + worst + MARGIN_MPS
        return e0 + worst + MARGIN_MPS + e_clean
    return bound


def recover_seconds(rows, t1):
    """Seconds after t1 until GPS_VALID and |e| <= 1 m/s hold for 10 s; None if never."""
    start = None
    for r in rows:
        if r["t"] < t1:
            continue
        ok = (r["status"] & GPS_VALID) and abs(r["speed"] - r["truth"]) <= RECOVER_ERR_MPS
        if ok:
            if start is None:
                start = r["t"]
            if r["t"] - start >= RECOVER_HOLD_S:
                return start - t1
        else:
            start = None
    return None


def check(args, clean, name, kinds, gps_window, flag, flag_window):
    log = os.path.join(args.work, name + ".log")
    cmd = [args.oneaxis, "fault"]
    for k in kinds:
        cmd += ["--kind", k]
    run(cmd + ["--seed", "7", clean["log"], log])
    fig, base = replay(args, log, name)
    rows = read_csv(base + ".csv")
    problems = []
    eval_from = fig["eval_from_s"]
    rail_s = float(kinds[0].split(":")[2]) if kinds[0].startswith("adc-rail") else 0.0
    spike = 0.0  # SPIKE_MPS before issue 14: the acceleration limit now refuses the spike
    bound = bound_for(rows, clean, gps_window, rail_s, spike)
    err_max, margin_min, worst_t = 0.0, None, None
    for r in rows:
        if r["t"] < eval_from:
            continue
        e = abs(r["speed"] - r["truth"])
        if e > err_max:
            err_max, worst_t = e, r["t"]
        m = bound(r["t"]) - e
        if margin_min is None or m < margin_min:
            margin_min = m
    bound_max = max(bound(r["t"]) for r in rows if r["t"] >= eval_from)
    if margin_min < 0:
        problems.append("speed error %.2f m/s at %.1f s above its bound" % (err_max, worst_t))

    # the outputs: one solution, one $POAX and one 0x300 + 0x301 frame per sample
    poax = poax_status(base + ".nmea")
    motion, distance = can_motion_status(base + ".can")
    n = len(rows)
    if n != clean["samples"] or rows[-1]["tick"] != clean["rows"][-1]["tick"]:
        problems.append("%d solutions (last tick %d), the clean drive has %d" % (n, rows[-1]["tick"], clean["samples"]))
    if len(poax) != n or len(motion) != n or distance != n:
        problems.append("outputs: %d $POAX, %d 0x300, %d 0x301 for %d samples" % (len(poax), len(motion), distance, n))
    dec = run([sys.executable, CAN_DECODE, "--dbc", DBC, base + ".can"], check=False).stdout.strip()
    if "counter_gaps=0 crc_errors=0" not in dec:
        problems.append("can_decode: " + dec)
    for i, r in enumerate(rows[:min(n, len(poax), len(motion))]):
        if poax[i] != r["status"] or motion[i] != r["status"]:
            problems.append("sample %d: status %02X, $POAX %02X, CAN %02X" % (i, r["status"], poax[i], motion[i]))
            break

    flags_ok = "-"
    if flag:
        lo, hi, mode = flag_window
        # the tick's own time: a filled sample gap is processed when the next record arrives
        inside = [r for r in rows if lo <= (r["tick"] - 1) * 0.1 < hi]
        have = [r for r in inside if r["status"] & flag]
        if not inside or (mode == "all" and len(have) != len(inside)) or (mode == "any" and not have):
            miss = [r["tick"] for r in inside if not r["status"] & flag]
            problems.append("%s at %d of %d samples in %.1f..%.1f s (%s wanted; first without: tick %s)" % (
                FLAG_NAMES[flag], len(have), len(inside), lo, hi, mode, miss[0] if miss else "-"))
        flags_ok = "%s %d/%d" % (FLAG_NAMES[flag], len(have), len(inside))
    raised = 0
    for r in rows:
        raised |= r["status"]

    rec = "-"
    if gps_window is not None:
        s = recover_seconds(rows, gps_window[1])
        if s is None or s > RECOVER_MAX_S:
            problems.append("no recovery within %g s after %g s" % (RECOVER_MAX_S, gps_window[1]))
        rec = "%.1f" % s if s is not None else "never"
    row = dict(name=name, kinds=" ".join(kinds), err_max=err_max, bound=bound_max, margin=margin_min, flags=flags_ok,
               raised="+".join(FLAG_NAMES[b] for b in FLAG_NAMES if raised & b), recover=rec, samples=n,
               poax=len(poax), frames=fig["can_frames"], epochs=fig["epochs"], nmea=fig["nmea_lines"],
               ok=not problems, problems=problems)
    return row


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--oneaxis")
    ap.add_argument("--work")
    ap.add_argument("--scenario", action="append", help="only these (default: all)")
    ap.add_argument("--table", action="store_true")
    ap.add_argument("--markdown", action="store_true")
    ap.add_argument("--list", action="store_true")
    args = ap.parse_args()
    if args.list:
        for s in SCENARIOS:
            print(s[0])
        return 0
    if not args.oneaxis or not args.work:
        ap.error("--oneaxis and --work are required")
    os.makedirs(args.work, exist_ok=True)
    clean_log = simulate(args, "car-highway")
    clean = clean_figures(args, clean_log)
    clean["log"] = clean_log
    print("reliability clean car-highway: samples=%d epochs=%d v_err_max=%.2f m/s" % (
        clean["samples"], clean["fig"]["epochs"], clean["err_max"]))
    wanted = args.scenario or [s[0] for s in SCENARIOS]
    unknown = set(wanted) - {s[0] for s in SCENARIOS}
    if unknown:
        print("scenarios.py: unknown scenario(s) %s" % ", ".join(sorted(unknown)), file=sys.stderr)
        return 2
    rows = []
    for s in SCENARIOS:
        if s[0] not in wanted:
            continue
        row = check(args, clean, *s)
        rows.append(row)
        print("reliability %s: err_max=%.2f m/s bound=%.2f flags=%s recover_s=%s samples=%d poax=%d can=%d: %s" % (
            row["name"], row["err_max"], row["bound"], row["flags"], row["recover"], row["samples"], row["poax"],
            row["frames"], "OK" if row["ok"] else "FAIL (" + "; ".join(row["problems"]) + ")"))
    if args.table or args.markdown:
        head = ["scenario", "fault", "err max m/s", "bound m/s", "flag in window", "flags seen", "recover s",
                "epochs", "$POAX", "CAN", "result"]
        lines = [[r["name"], r["kinds"], "%.2f" % r["err_max"], "%.2f" % r["bound"], r["flags"], r["raised"],
                  r["recover"], str(r["epochs"]), str(r["poax"]), str(r["frames"]), "OK" if r["ok"] else "FAIL"]
                 for r in rows]
        if args.markdown:
            print("| " + " | ".join(head) + " |")
            print("|" + "---|" * len(head))
            for line in lines:
                print("| " + " | ".join(line) + " |")
        else:
            widths = [max(len(h), *(len(line[i]) for line in lines)) for i, h in enumerate(head)]
            print("  ".join(h.ljust(w) for h, w in zip(head, widths)))
            for line in lines:
                print("  ".join(c.ljust(w) for c, w in zip(line, widths)))
    failed = sum(not r["ok"] for r in rows)
    print("reliability: %d passed, %d failed" % (len(rows) - failed, failed))
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main())

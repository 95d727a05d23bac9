#!/usr/bin/python3
"""app_values.py - the app's CAN frames and $POAX sentences carry the solutions the core made.

    app_values.py --dbc docs/can/oneaxis.dbc SOLUTIONS.csv CAPTURE.candump SERIAL.nmea

SOLUTIONS.csv is `oneaxis replay --csv` (one row per sample: t_s, tick, speed_mps, distance_m,
bias_mps2, gps_speed_mps, resets, epochs, status, ...), written from the same run as the
`--candump` and `--nmea-out` files. Frames are matched to rows by timestamp (the replay stamps
a frame with its sample's time), sentences to rows in order (10 Hz: one per sample). Each value
decoded by canmatrix (DBC) or parsed by pynmea2 must equal the CSV value to within half the
coarser of the two resolutions (the CSV is itself rounded), the counts and status exactly
(status may only add bit 3, the encoder's own saturation flag).

Prints: app-values frames=N sentences=M compared=K mismatches=0
"""
import argparse
import csv
import logging
import sys
from decimal import Decimal

logging.getLogger("canmatrix").setLevel(logging.ERROR)

import can  # noqa: E402
import canmatrix  # noqa: E402
import canmatrix.formats  # noqa: E402
import pynmea2  # noqa: E402

STATUS_SATURATED = 1 << 3


def resolution(text):
    """The resolution a decimal string was printed with ("0.0746" -> 0.0001)."""
    return Decimal(1).scaleb(Decimal(text).as_tuple().exponent)


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--dbc", required=True)
    ap.add_argument("solutions")
    ap.add_argument("candump")
    ap.add_argument("serial")
    args = ap.parse_args()

    with open(args.solutions) as f:
        rows = list(csv.DictReader(f))
    by_time = {Decimal(r["t_s"]).quantize(Decimal("0.001")): r for r in rows}
    db = canmatrix.formats.loadp_flat(args.dbc)
    counts = dict(frames=0, sentences=0, compared=0, mismatches=0)
    problems = []

    def problem(msg):
        counts["mismatches"] += 1
        if len(problems) < 20:
            problems.append(msg)

    def near(what, got, csv_text, step):
        """got (a decoded Decimal) against a CSV decimal string, within half of both steps."""
        counts["compared"] += 1
        if csv_text == "":
            problem("%s: %s decoded, the CSV has no value" % (what, got))
            return
        want = Decimal(csv_text)
        tol = (Decimal(step) + resolution(csv_text)) / 2
        if abs(Decimal(got) - want) > tol:
            problem("%s: %s, the core's solution says %s" % (what, got, csv_text))

    def exact(what, got, want):
        counts["compared"] += 1
        if int(got) != int(want):
            problem("%s: %s, the core's solution says %s" % (what, got, want))

    def status(what, got, want):
        counts["compared"] += 1
        if int(got) & ~STATUS_SATURATED != int(want) & ~STATUS_SATURATED or int(got) & int(want) != int(want):
            problem("%s: status %02X, the core's solution says %02X" % (what, int(got), int(want)))

    with open(args.candump) as f:
        frames = list(can.CanutilsLogReader(f))
    for msg in frames:
        counts["frames"] += 1
        t = Decimal(repr(msg.timestamp)).quantize(Decimal("0.001"))
        row = by_time.get(t)
        frame = db.frame_by_id(canmatrix.ArbitrationId(msg.arbitration_id, extended=msg.is_extended_id))
        where = "frame at %s id %X" % (t, msg.arbitration_id)
        if row is None or frame is None:
            problem("%s: no solution at that time, or not in the DBC" % where)
            continue
        d = {k: v.phys_value for k, v in frame.decode(bytes(msg.data)).items()}
        if frame.name == "OA_Motion":
            near(where + " speed", d["Motion_Speed"], row["speed_mps"], "0.001")
            status(where, d["Motion_Status"], row["status"])
        elif frame.name == "OA_Distance":
            near(where + " distance", d["Distance_Distance"], row["distance_m"], "0.01")
        elif frame.name == "OA_Estimator":
            near(where + " bias", d["Estimator_Bias"], row["bias_mps2"], "0.0001")
            exact(where + " resets", d["Estimator_Resets"], row["resets"])
        elif frame.name == "OA_Aiding":
            exact(where + " epochs", d["Aiding_Epochs"], row["epochs"])
            if row["gps_speed_mps"] != "":
                near(where + " GPS speed", d["Aiding_GpsSpeed"], row["gps_speed_mps"], "0.001")

    with open(args.serial, "rb") as f:
        lines = [l.rstrip("\r") for l in f.read().decode("ascii", errors="replace").split("\n")]
    sentences = [l for l in lines if l.startswith("$POAX,")]
    if len(sentences) != len(rows):
        problem("%d sentences for %d samples (expected one per sample at 10 Hz)" % (len(sentences), len(rows)))
    for line, row in zip(sentences, rows):
        counts["sentences"] += 1
        where = "sentence at %s" % row["t_s"]
        fields = pynmea2.parse(line, check=True).data[1:]
        near(where + " speed", fields[1], row["speed_mps"], resolution(fields[1]))
        near(where + " distance", fields[2], row["distance_m"], resolution(fields[2]))
        if int(row["epochs"]) == 0:
            counts["compared"] += 1
            if fields[3] != "" or fields[4] != "":
                problem("%s: bias/sigma %r %r before the first epoch" % (where, fields[3], fields[4]))
        else:
            near(where + " bias", fields[3], row["bias_mps2"], resolution(fields[3]))
        status(where, int(fields[5], 16), row["status"])
        exact(where + " resets", fields[6], row["resets"])

    for p in problems:
        print("app-values: " + p, file=sys.stderr)
    print("app-values frames=%d sentences=%d compared=%d mismatches=%d" % (
        counts["frames"], counts["sentences"], counts["compared"], counts["mismatches"]))
    ok = counts["frames"] > 0 and counts["sentences"] > 0 and counts["mismatches"] == 0
    return 0 if ok else 1


if __name__ == "__main__":
    sys.exit(main())

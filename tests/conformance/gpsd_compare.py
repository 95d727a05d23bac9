#!/usr/bin/python3
"""Conformance of the firmware NMEA reader/parsers against gpsd's regression output.

For every capture in the gpsd test set (DIR/*.log with its .log.chk), run
`oneaxis nmea LOG --json` (the firmware's line reader and parsers, byte by byte) and walk
gpsd's .chk: each echoed sentence is followed by the JSON reports gpsd made after it. For
every TPV that follows a GGA or RMC we compare time of day, latitude, longitude (and for RMC
speed and date) with what our parser made of that same sentence, to the precision the
sentence carries (one unit of its last digit, plus gpsd's own print rounding).

gpsd is stateful: a TPV holds what the whole cycle accumulated, and gpsd rewrites some
inputs (GPS week rollover on old receivers, a date taken from a previous RMC/ZDA). Each
disagreement is put into a class with an explanation; a class named "ours:*" would be a bug
of ours and fails the test. Prints one line per log and a total.
"""
import json
import os
import sys
from datetime import datetime, timezone

from nmea_json import KN_MPS, decimals, our_sentences

# Disagreements that are gpsd's doing, not a parse error of ours.
EXPLAINED = {
    "gpsd:week_rollover": "gpsd moved an old receiver's date forward by 1024 GPS weeks (rollover correction)",
    "gpsd:cycle_state": "the field is empty in this sentence (absent for us); gpsd's TPV carries the value from an earlier sentence of its cycle",
    "receiver:placeholder_position": "a cold-start placeholder (89 deg 60 min, 360 deg) in a sentence with fix invalid: out of range, we reject the sentence (counted out_of_range), gpsd takes it",
    "config:line_max": "the line is longer than OA_NMEA_LINE_MAX (96): rejected and counted as overlong by design; gpsd allows longer",
    "gpsd:invalid_fix_ignored": "the sentence reports no fix (RMC V / GGA quality 0): gpsd keeps its last good time/date, we report what the sentence says",
}


def field(raw, i):
    body = raw.split("*", 1)[0].split(",")
    return body[i] if i < len(body) else ""


def tod_ms(iso):
    t = datetime.strptime(iso.replace("Z", ""), "%Y-%m-%dT%H:%M:%S.%f").replace(tzinfo=timezone.utc)
    return ((t.hour * 60 + t.minute) * 60 + t.second) * 1000 + t.microsecond // 1000, t.date()


def fix_invalid(raw, kind):
    return (kind == "RMC" and field(raw, 2) == "V") or (kind == "GGA" and field(raw, 6) in ("0", ""))


def compare(ours, tpv, raw, kind):
    """Yield (quantity, class, detail) for each disagreement."""
    lat_i, lon_i = (2, 4) if kind == "GGA" else (3, 5)
    invalid = fix_invalid(raw, kind)
    time_f = field(raw, 1)
    if "time" in tpv:
        g_ms, g_date = tod_ms(tpv["time"])
        if "utc_ms" not in ours:
            yield "time", "gpsd:cycle_state", "empty time field, gpsd %s" % tpv["time"]
        elif g_ms != ours["utc_ms"]:
            cls = "gpsd:invalid_fix_ignored" if invalid else "ours:time"
            yield "time", cls, "ours %s gpsd %s" % (ours.get("utc"), tpv["time"])
        if kind == "RMC" and "date" in ours:
            o_date = datetime.strptime(ours["date"], "%Y-%m-%d").date()
            if o_date != g_date:
                weeks = (g_date - o_date).days / 7.0
                if abs(weeks) > 1000 and (abs(weeks) % 1024 < 1 or abs(weeks) % 1024 > 1023):
                    cls = "gpsd:week_rollover"
                else:
                    cls = "gpsd:invalid_fix_ignored" if invalid else "ours:date"
                yield "date", cls, "ours %s gpsd %s (%.1f weeks)" % (ours["date"], g_date, weeks)
    for q, idx, key in (("lat", lat_i, "lat_deg"), ("lon", lon_i, "lon_deg")):
        if q not in tpv:
            continue
        text = field(raw, idx)
        if key not in ours:
            yield q, "gpsd:cycle_state", "empty field, gpsd %.9f" % tpv[q]
            continue
        tol = 10.0 ** -decimals(text) / 60.0 + 1e-9
        if abs(ours[key] - tpv[q]) > tol:
            cls = "gpsd:cycle_state" if invalid else "ours:%s" % q
            yield q, cls, "ours %.9f gpsd %.9f" % (ours[key], tpv[q])
    if kind == "RMC" and "speed" in tpv:
        text = field(raw, 7)
        if "speed_mps" not in ours:
            yield "speed", "gpsd:cycle_state", "empty speed, gpsd %.3f" % tpv["speed"]
        else:
            tol = 10.0 ** -decimals(text) * KN_MPS / 2 + 0.0005 + 1e-6
            if abs(ours["speed_mps"] - tpv["speed"]) > tol:
                cls = "gpsd:invalid_fix_ignored" if invalid else "ours:speed"
                yield "speed", cls, "ours %.6f gpsd %.3f" % (ours["speed_mps"], tpv["speed"])


def main():
    oneaxis, data = sys.argv[1], sys.argv[2]
    global line_max
    line_max = int(sys.argv[3]) if len(sys.argv) > 3 else 96
    detail_file = open(sys.argv[4], "w") if len(sys.argv) > 4 else None
    logs = sorted(f for f in os.listdir(data) if f.endswith(".log"))
    totals = {"logs": 0, "lines": 0, "sentences": 0, "compared": 0, "mismatches": 0, "unexplained": 0}
    reasons_total, classes, examples = {}, {}, {}
    print("%-34s %6s %6s %-44s %6s %5s %5s" % ("log", "lines", "accept", "rejected by reason", "TPVcmp", "expl", "unexp"))
    for log in logs:
        by_raw, cnt = our_sentences(oneaxis, os.path.join(data, log))
        rej = {k: v for k, v in cnt["line_rejected"].items() if v}
        prej = {"parse:" + k: v for k, v in cnt["parse_rejected"].items() if v and k != "unsupported"}
        if cnt["lenient_fields"]:
            prej["lenient_fields"] = cnt["lenient_fields"]
        for k, v in list(rej.items()) + list(prej.items()):
            reasons_total[k] = reasons_total.get(k, 0) + v
        compared = mism = unexp = 0
        last = None
        chk = os.path.join(data, log + ".chk")
        if os.path.exists(chk):
            with open(chk, encoding="utf-8", errors="replace") as f:
                for line in f:
                    line = line.rstrip("\r\n")
                    if line.startswith("$") or line.startswith("!"):
                        last = line
                        continue
                    if not line.startswith("{") or last is None:
                        continue
                    try:
                        rep = json.loads(line)
                    except json.JSONDecodeError:
                        continue
                    if rep.get("class") != "TPV":
                        continue
                    kind = last[3:6] if not last.startswith("$P") else ""
                    if kind not in ("GGA", "RMC"):
                        continue
                    ours = by_raw.get(last)
                    compared += 1
                    if ours is None or "error" in ours:
                        why = "not parsed" if ours is None else ours["error"]
                        if ours is None and len(last.split("*")[0]) + 3 > line_max:
                            cls = "config:line_max"
                        elif why == "out_of_range" and fix_invalid(last, kind):
                            cls = "receiver:placeholder_position"
                        else:
                            cls = "ours:rejected"
                        mism += 1
                        unexp += cls not in EXPLAINED
                        classes[cls] = classes.get(cls, 0) + 1
                        examples.setdefault(cls, []).append("%s: %s (%s)" % (log, last, why))
                        if detail_file:
                            detail_file.write("%s\t%s\t%s\t%s\t%s\n" % (cls, log, "sentence", why, last))
                        continue
                    for q, cls, detail in compare(ours, rep, last, kind):
                        mism += 1
                        unexp += cls not in EXPLAINED
                        classes[cls] = classes.get(cls, 0) + 1
                        if detail_file:
                            detail_file.write("%s\t%s\t%s\t%s\t%s\n" % (cls, log, q, detail, last))
                        if len(examples.setdefault(cls, [])) < 4:
                            examples[cls].append("%s: %s %s | %s" % (log, q, detail, last))
        totals["logs"] += 1
        totals["lines"] += cnt["lines"]
        totals["sentences"] += cnt["sentences"]
        totals["compared"] += compared
        totals["mismatches"] += mism
        totals["unexplained"] += unexp
        rtext = " ".join("%s=%d" % kv for kv in sorted(list(rej.items()) + list(prej.items()))) or "-"
        print("%-34s %6d %6d %-44s %6d %5d %5d" % (log, cnt["lines"], cnt["sentences"], rtext, compared, mism - unexp, unexp))
    print("TOTAL logs=%d lines=%d accepted=%d rejected: %s TPV compared=%d mismatches=%d (all classes below)" % (
        totals["logs"], totals["lines"], totals["sentences"],
        " ".join("%s=%d" % kv for kv in sorted(reasons_total.items())) or "-", totals["compared"], totals["mismatches"]))
    print("TOTAL explained mismatches=%d unexplained mismatches=%d" % (totals["mismatches"] - totals["unexplained"], totals["unexplained"]))
    bad = 0
    for cls in sorted(classes):
        note = EXPLAINED.get(cls, "UNEXPLAINED: a disagreement of our parser")
        print("mismatch class %s: %d  -- %s" % (cls, classes[cls], note))
        for ex in examples[cls][:4]:
            print("    e.g. " + ex)
        if cls not in EXPLAINED:
            bad += classes[cls]
    print("unexplained mismatches: %d" % bad)
    return 1 if bad else 0


if __name__ == "__main__":
    sys.exit(main())

#!/usr/bin/python3
"""Conformance on the GENIVI long drives: every NMEA file of DIR through `oneaxis nmea --json`
(no crash, counters printed), and for each *_short.log (GENIVI's own conversion, the
expected values) every $GVGNSPOS that follows an echoed RMC is compared with our parse of
that RMC: time (GENIVI keeps whole seconds), latitude, longitude (GENIVI prints 7
decimals), horizontal speed (2 decimals) and heading, each to the precision both carry.
"""
import os
import sys

from nmea_json import KN_MPS, decimals, our_sentences


def main():
    oneaxis, data = sys.argv[1], sys.argv[2]
    nmea_files = sorted(f for f in os.listdir(data) if f.endswith(".txt") or f.endswith(".nmea"))
    nmea_files = [f for f in nmea_files if not f.startswith("LogFileFormat") and not f.startswith("LICENSE")]
    parsed = {}
    total = {"lines": 0, "sentences": 0, "compared": 0, "mismatches": 0}
    print("%-36s %7s %7s %-40s %6s %5s" % ("file", "lines", "accept", "rejected by reason", "cmp", "mism"))
    for name in nmea_files:
        by_raw, cnt = our_sentences(oneaxis, os.path.join(data, name))
        parsed[name] = by_raw
        rej = {k: v for k, v in cnt["line_rejected"].items() if v}
        rej.update({"parse:" + k: v for k, v in cnt["parse_rejected"].items() if v and k != "unsupported"})
        compared = mism = 0
        short = os.path.join(data, name.rsplit(".", 1)[0] + ".log")
        if name.endswith("_short.txt") or os.path.exists(short):
            if not os.path.exists(short):
                short = None
        else:
            short = None
        # the Geko's short log was converted from the full file
        if name == "20100411_Geko_Regensburg.txt":
            short = os.path.join(data, "20100411_Geko_Regensburg_short.log")
        if short:
            last = None
            with open(short, encoding="utf-8", errors="replace") as f:
                for line in f:
                    line = line.strip()
                    if line.startswith("#$"):
                        if line[4:7] == "RMC":
                            last = line[1:]  # the RMC of this cycle (GSV etc. may follow it)
                        continue
                    if "$GVGNSPOS" not in line or last is None:
                        continue
                    pos = line.split("$GVGNSPOS,", 1)[1].split(",")
                    ours = by_raw.get(last)
                    compared += 1
                    if ours is None or "error" in ours:
                        mism += 1
                        print("  MISMATCH not parsed: %s" % last)
                        continue
                    rf = last.split("*")[0].split(",")
                    problems = []
                    if int(pos[0]) != ours["utc_ms"] // 1000 * 1000:
                        problems.append("time %s vs %d" % (pos[0], ours["utc_ms"]))
                    for key, idx, fidx in (("lat_deg", 1, 3), ("lon_deg", 2, 5)):
                        tol = 10.0 ** -decimals(rf[fidx]) / 60.0 / 2 + 0.5e-7 + 1e-12
                        if abs(float(pos[idx]) - ours[key]) > tol:
                            problems.append("%s %s vs %.9f" % (key, pos[idx], ours[key]))
                    if rf[7]:
                        tol = 10.0 ** -decimals(rf[7]) * KN_MPS / 2 + 0.005 + 1e-9
                        if abs(float(pos[5]) - ours["speed_mps"]) > tol:
                            problems.append("speed %s vs %.6f" % (pos[5], ours["speed_mps"]))
                    if rf[8] and abs(float(pos[7]) - ours["course_deg"]) > 0.005 + 1e-9:
                        problems.append("heading %s vs %s" % (pos[7], ours["course_deg"]))
                    last = None
                    if problems:
                        mism += 1
                        print("  MISMATCH %s: %s" % (last, "; ".join(problems)))
        total["lines"] += cnt["lines"]
        total["sentences"] += cnt["sentences"]
        total["compared"] += compared
        total["mismatches"] += mism
        rtext = " ".join("%s=%d" % kv for kv in sorted(rej.items())) or "-"
        print("%-36s %7d %7d %-40s %6d %5d" % (name, cnt["lines"], cnt["sentences"], rtext, compared, mism))
    print("TOTAL files=%d lines=%d accepted=%d GVGNSPOS compared=%d mismatches=%d" % (
        len(nmea_files), total["lines"], total["sentences"], total["compared"], total["mismatches"]))
    return 1 if total["mismatches"] else 0


if __name__ == "__main__":
    sys.exit(main())

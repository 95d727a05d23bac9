#!/usr/bin/python3
"""nmea_check.py - parse $POAX sentences with pynmea2 and compare them with their inputs.

    nmea_check.py SENTENCES [--expect sentences.jsonl] [--poax-only]

Every line must end in CRLF, be at most 82 characters, and parse with
pynmea2.parse(line, check=True) (checksum verified by pynmea2) as a proprietary sentence
of manufacturer OAX with seven fields. With --expect (tests/output/gen_outputs' JSON lines),
each field is compared with the value computed here from the solution the encoder was given:
rounded half away from zero to the field's decimals, clamped to the field's width (a clamp
must show as status bit 3, OA_STATUS_SATURATED), empty where docs/output.md says unknown.

Prints: nmea-check sentences=N checksum_errors=0 mismatches=0 max_len=L ...
"""
import argparse
import datetime
import json
import sys
from decimal import Decimal
from fractions import Fraction
from math import floor

import pynmea2

Q32 = 1 << 32
STATUS_SATURATED = 1 << 3
NMEA_MAX = 82


class OAX(pynmea2.ProprietarySentence):
    """$POAX as docs/output.md defines it (pynmea2 registers it by manufacturer code)."""
    fields = (
        ("Blank", "_blank"),
        ("UTC time of day", "timestamp", pynmea2.nmea_utils.timestamp),
        ("Speed, m/s", "speed", Decimal),
        ("Distance, m", "distance", Decimal),
        ("Bias, m/s^2", "bias", Decimal),
        ("Speed 1 sigma, m/s", "speed_sigma", Decimal),
        ("Status flags, hex", "status"),
        ("Speed resets", "resets", int),
    )


def round_half_away(x):
    n = floor(abs(x) + Fraction(1, 2))
    return -n if x < 0 else n


def field(q32, decimals, lo, hi):
    """(text, clamped) the encoder must print for a Q32 value."""
    v = round_half_away(Fraction(q32, Q32) * 10 ** decimals)
    clamped = v > hi or v < lo
    v = max(lo, min(hi, v))
    text = "%s%d.%0*d" % ("-" if v < 0 else "", abs(v) // 10 ** decimals, decimals, abs(v) % 10 ** decimals)
    return text, clamped


def expected_fields(e):
    sat = False
    out = {}
    utc = e["utc_ms"]
    if utc < 86400000:
        s = utc // 1000
        out["utc"] = "%02d%02d%02d.%02d" % (s // 3600, s // 60 % 60, s % 60, utc % 1000 // 10)
    else:
        out["utc"] = ""
    out["speed"], c = field(e["speed_q32"], 3, -999999, 999999)
    sat |= c
    d = e["distance_decimals"]
    dist_limit = 10 ** (7 + d) - 1  # 7 integer digits
    out["distance"], c = field(e["distance_q32"], d, -dist_limit, dist_limit)
    sat |= c
    if e["epochs"]:
        out["bias"], c = field(e["bias_q32"], 4, -999999, 999999)
        sat |= c
        out["speed_sigma"], c = field(e["speed_sigma_q32"], 3, 0, 999999)
        sat |= c
    else:
        out["bias"] = out["speed_sigma"] = ""
    out["status"] = "%02X" % (e["status"] | (STATUS_SATURATED if sat else 0))
    out["resets"] = str(e["resets"])
    return out


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("sentences")
    ap.add_argument("--expect")
    ap.add_argument("--poax-only", action="store_true",
                    help="check the $POAX data sentences of a serial stream that carries other lines too "
                         "(counted; other $ sentences must still pass pynmea2's checksum)")
    args = ap.parse_args()
    with open(args.sentences, "rb") as f:
        raw = f.read().decode("ascii", errors="replace")
    pieces = raw.split("\n")
    unterminated = pieces.pop() != ""  # text after the last LF: a line without its CRLF
    lines, crlf = [], []
    other_lines = 0
    other_sentences = []
    for piece in pieces:
        line = piece[:-1] if piece.endswith("\r") else piece
        if args.poax_only and not line.startswith("$POAX,"):
            other_lines += 1
            if line.startswith("$"):
                other_sentences.append(line)  # another sentence: its checksum is still checked
            continue
        lines.append(line)
        crlf.append(piece.endswith("\r"))
    expected = None
    if args.expect:
        with open(args.expect) as f:
            expected = [json.loads(line) for line in f if line.strip()]

    counts = dict(sentences=0, checksum_errors=0, mismatches=0, empty_utc=0, empty_bias=0, saturated=0,
                  other_lines=other_lines)
    max_len = 0
    problems = []

    def problem(kind, msg):
        counts[kind] += 1
        if len(problems) < 20:
            problems.append(msg)

    if unterminated:
        problem("mismatches", "the stream ends inside a line (no CRLF)")
    if expected is not None and len(expected) != len(lines):
        problem("mismatches", "%d sentences, %d expectations" % (len(lines), len(expected)))
    for i, line in enumerate(lines):
        counts["sentences"] += 1
        max_len = max(max_len, len(line) + 2)
        if not crlf[i] or len(line) + 2 > NMEA_MAX:
            problem("mismatches", "sentence %d: %d characters with CRLF, CRLF %s" % (i, len(line) + 2, crlf[i]))
        try:
            msg = pynmea2.parse(line, check=True)
        except pynmea2.ChecksumError as exc:
            problem("checksum_errors", "sentence %d: %s" % (i, exc))
            continue
        except pynmea2.ParseError as exc:
            problem("mismatches", "sentence %d: pynmea2: %s" % (i, exc))
            continue
        if not isinstance(msg, OAX) or len(msg.data) != 8:
            problem("mismatches", "sentence %d: %r is not a 7-field $POAX" % (i, line))
            continue
        got = dict(zip(("utc", "speed", "distance", "bias", "speed_sigma", "status", "resets"), msg.data[1:]))
        counts["empty_utc"] += got["utc"] == ""
        counts["empty_bias"] += got["bias"] == ""
        counts["saturated"] += bool(int(got["status"], 16) & STATUS_SATURATED)
        # the typed accessors must work on every sentence (pynmea2's own time parser)
        if got["utc"] and not isinstance(msg.timestamp, datetime.time):
            problem("mismatches", "sentence %d: pynmea2 timestamp %r" % (i, msg.timestamp))
        if expected is None or i >= len(expected):
            continue
        want = expected_fields(expected[i])
        for key, text in want.items():
            if got[key] != text:
                problem("mismatches", "sentence %d: %s is %r, expected %r (%s)" % (i, key, got[key], text, line))
        if want["speed"] and msg.speed != Decimal(want["speed"]):
            problem("mismatches", "sentence %d: pynmea2 speed %s" % (i, msg.speed))
        if want["utc"]:
            ms = expected[i]["utc_ms"] // 10 * 10
            t = msg.timestamp
            if (t.hour * 3600 + t.minute * 60 + t.second) * 1000 + (t.microsecond + 500) // 1000 != ms:
                problem("mismatches", "sentence %d: pynmea2 time %s, expected %d ms" % (i, t, ms))
    for line in other_sentences:
        try:
            pynmea2.parse(line, check=True)
        except pynmea2.ChecksumError as exc:
            problem("checksum_errors", "other sentence %r: %s" % (line, exc))
        except pynmea2.ParseError as exc:
            problem("mismatches", "other sentence %r: pynmea2: %s" % (line, exc))
    for p in problems:
        print("nmea-check: " + p, file=sys.stderr)
    print("nmea-check sentences=%d checksum_errors=%d mismatches=%d max_len=%d empty_utc=%d empty_bias=%d saturated=%d%s%s" % (
        counts["sentences"], counts["checksum_errors"], counts["mismatches"], max_len, counts["empty_utc"],
        counts["empty_bias"], counts["saturated"],
        " other_lines=%d" % other_lines if args.poax_only else "",
        "" if expected is not None else " (no expectations)"))
    return 0 if counts["sentences"] > 0 and counts["checksum_errors"] == 0 and counts["mismatches"] == 0 else 1


if __name__ == "__main__":
    sys.exit(main())

#!/usr/bin/python3
"""can_decode.py - decode a candump -L log with docs/can/oneaxis.dbc (canmatrix) and check it.

    can_decode.py --dbc docs/can/oneaxis.dbc LOG [--expect frames.jsonl] [--base-id 0x300] [--ignore-unknown]

LOG is read with python-can's CanutilsLogReader (the candump -L format:
"(1700000000.000000) vcan0 300#0102030405060708"); every frame is decoded by canmatrix from
the DBC, not by our code. Always checked, from the frames alone:
  - every identifier is a message of the DBC (J1939 frames are found by PGN, any source address);
  - every oneaxis frame has DLC 8, CRC-8 SAE J1850 of bytes 0..6 in byte 7, bits 49..51 zero,
    and a 4-bit counter that is the previous one + 1 (mod 16) for its identifier;
  - every decoded value lies in its DBC range;
  - J1939 PGN 65256: priority 6, SPN 517 at most 0xFAFF, the other SPNs 0xFFFF (not available),
    and SPN 517 decodes to the same raw value with canmatrix's own J1939 DBC.
With --expect (the JSON lines tests/output/gen_outputs writes: per frame the input of each
data signal), every data signal is compared with the value the encoder was given, rounded to
the signal's factor (half away from zero) and clamped to its raw range, and the Saturated bit
with whether a clamp happened. A DBC signal the expectations do not cover is a mismatch.

Prints one summary line and exits 0 only when every count of problems is 0:
  can-decode frames=N ids=300,301,... counter_gaps=0 crc_errors=0 mismatches=0 ...
"""
import argparse
import json
import os
import sys
from fractions import Fraction
from math import floor

import logging

logging.getLogger("canmatrix").setLevel(logging.ERROR)  # its import warns "ldf is not supported"

import can  # noqa: E402
import canmatrix  # noqa: E402
import canmatrix.formats  # noqa: E402

Q32 = 1 << 32
J1939_PGN_VDS = 65256
J1939_SPEED_MAX_RAW = 0xFAFF  # J1939-71 SPN 517: 250.996 km/h, above it are error/NA codes
TAIL = ("Saturated", "Counter", "CRC")
DBC_BASE_ID = 0x300  # OA_CAN_BASE_ID, the base docs/can/oneaxis.dbc is written for


def crc8_j1850(data):
    crc = 0xFF
    for byte in data:
        crc ^= byte
        for _ in range(8):
            crc = ((crc << 1) ^ 0x1D) & 0xFF if crc & 0x80 else (crc << 1) & 0xFF
    return crc ^ 0xFF


assert crc8_j1850(b"123456789") == 0x4B, "CRC-8 SAE J1850 check value"


def round_half_away(x):
    n = floor(abs(x) + Fraction(1, 2))
    return -n if x < 0 else n


def raw_range(sig):
    if sig.is_signed:
        return -(1 << (sig.size - 1)), (1 << (sig.size - 1)) - 1
    return 0, (1 << sig.size) - 1


def load_dbc(path):
    return canmatrix.formats.loadp_flat(path)


def find_frame(db, arb_id, extended):
    frame = db.frame_by_id(canmatrix.ArbitrationId(arb_id, extended=extended))
    if frame is None and extended:  # J1939: same PGN from another source address
        pgn = canmatrix.ArbitrationId(arb_id, extended=True).pgn
        # (CanMatrix.frame_by_pgn raises on the 11-bit frames of a mixed DBC)
        for candidate in db.frames:
            if candidate.arbitration_id.extended and candidate.arbitration_id.pgn == pgn:
                return candidate
    return frame


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("log")
    ap.add_argument("--dbc", required=True)
    ap.add_argument("--expect")
    ap.add_argument("--j1939-dbc", default=os.path.join(os.path.dirname(canmatrix.__file__), "j1939.dbc"))
    ap.add_argument("--base-id", type=lambda v: int(v, 0), default=DBC_BASE_ID,
                    help="the board's base identifier when not the DBC's 0x300 (11-bit ids are shifted back)")
    ap.add_argument("--ignore-unknown", action="store_true",
                    help="count identifiers the DBC does not define, but do not fail on them (a shared bus)")
    args = ap.parse_args()

    db = load_dbc(args.dbc)
    j1939_db = load_dbc(args.j1939_dbc)
    j1939_vds = j1939_db.frame_by_pgn(J1939_PGN_VDS)
    if j1939_vds is None:
        print("can-decode: canmatrix's J1939 DBC has no PGN 65256", file=sys.stderr)
        return 2
    expected = None
    if args.expect:
        with open(args.expect) as f:
            expected = [json.loads(line) for line in f if line.strip()]

    counts = dict(frames=0, counter_gaps=0, crc_errors=0, mismatches=0, unknown_ids=0, range_errors=0,
                  saturated_frames=0, checked_signals=0)
    ids = set()
    last_counter = {}
    problems = []

    def problem(kind, msg):
        counts[kind] += 1
        if len(problems) < 20:
            problems.append(msg)

    with open(args.log) as f:
        messages = list(can.CanutilsLogReader(f))
    if expected is not None and len(expected) != len(messages):
        problem("mismatches", "log has %d frames, expectations %d" % (len(messages), len(expected)))

    for index, msg in enumerate(messages):
        counts["frames"] += 1
        data = bytes(msg.data)
        where = "frame %d id %X" % (index, msg.arbitration_id)
        dbc_id = msg.arbitration_id if msg.is_extended_id else msg.arbitration_id - args.base_id + DBC_BASE_ID
        frame = find_frame(db, dbc_id, msg.is_extended_id) if 0 <= dbc_id else None
        if frame is None:
            problem("unknown_ids", where + ": not in the DBC")
            continue
        ids.add(("%08X" if msg.is_extended_id else "%03X") % msg.arbitration_id)
        if len(data) != frame.size:
            problem("mismatches", "%s: dlc %d, DBC says %d" % (where, len(data), frame.size))
            continue
        decoded = frame.decode(data)
        if dbc_id == msg.arbitration_id and frame.arbitration_id.id == dbc_id:
            # the database-level API users call must give the same (see docs/output.md, VFrameFormat)
            via_db = db.decode(canmatrix.ArbitrationId(dbc_id, extended=msg.is_extended_id), data)
            if {k: v.raw_value for k, v in via_db.items()} != {k: v.raw_value for k, v in decoded.items()}:
                problem("mismatches", where + ": CanMatrix.decode disagrees with Frame.decode")
        for name, value in decoded.items():
            sig = value.signal
            if msg.is_extended_id and sig.size == 16 and value.raw_value >= 0xFE00:
                continue  # J1939 error / not-available words: checked per SPN below
            if not (sig.min <= value.phys_value <= sig.max):
                problem("range_errors", "%s: %s=%s outside [%s, %s]" % (where, name, value.phys_value, sig.min, sig.max))

        prefix = None
        if not msg.is_extended_id:
            prefix = frame.signals[0].name.split("_")[0]
            if crc8_j1850(data[:7]) != data[7] or decoded[prefix + "_CRC"].raw_value != data[7]:
                problem("crc_errors", "%s: CRC %02X, bytes 0..6 give %02X" % (where, data[7], crc8_j1850(data[:7])))
            if (data[6] >> 1) & 0x7:
                problem("mismatches", "%s: reserved bits 49..51 not zero" % where)
            counter = decoded[prefix + "_Counter"].raw_value
            if msg.arbitration_id in last_counter and counter != (last_counter[msg.arbitration_id] + 1) % 16:
                problem("counter_gaps", "%s: counter %d after %d" % (where, counter, last_counter[msg.arbitration_id]))
            last_counter[msg.arbitration_id] = counter
            if decoded[prefix + "_Saturated"].raw_value:
                counts["saturated_frames"] += 1
        else:
            arb = canmatrix.ArbitrationId(msg.arbitration_id, extended=True)
            if arb.pgn != J1939_PGN_VDS or (msg.arbitration_id >> 26) & 7 != 6:
                problem("mismatches", "%s: PGN %d priority %d, want 65256 priority 6" % (where, arb.pgn, (msg.arbitration_id >> 26) & 7))
            theirs = j1939_vds.decode(data)
            ours = decoded["VDS_NavigationBasedVehicleSpeed"].raw_value
            if theirs["Navigation_Based_Vehicle_Speed"].raw_value != ours:
                problem("mismatches", "%s: SPN 517 raw %s in canmatrix's J1939 DBC, %s in ours" % (where, theirs["Navigation_Based_Vehicle_Speed"].raw_value, ours))
            if ours > J1939_SPEED_MAX_RAW:
                problem("range_errors", "%s: SPN 517 raw %X above 0xFAFF" % (where, ours))
            for name in ("VDS_CompassBearing", "VDS_Pitch", "VDS_Altitude"):
                if decoded[name].raw_value != 0xFFFF:
                    problem("mismatches", "%s: %s raw %X, want 0xFFFF (not available)" % (where, name, decoded[name].raw_value))

        if expected is None or index >= len(expected):
            continue
        exp = expected[index]
        if exp["id"] not in (msg.arbitration_id, dbc_id) or bool(exp["extended"]) != msg.is_extended_id:
            problem("mismatches", "%s: expectations are for id %X" % (where, exp["id"]))
            continue
        saturated = False
        status_input = None
        for sig in frame.signals:
            name = sig.name
            if prefix is not None and name[len(prefix) + 1:] in TAIL:
                continue
            if name in ("VDS_CompassBearing", "VDS_Pitch", "VDS_Altitude"):
                continue  # checked above: not available
            if name not in exp["values"]:
                problem("mismatches", "%s: DBC signal %s has no expected value" % (where, name))
                continue
            given = exp["values"][name]
            lo, hi = raw_range(sig)
            if name == "VDS_NavigationBasedVehicleSpeed":
                kmh = abs(Fraction(given["q32"], Q32)) * Fraction(36, 10)
                want = round_half_away(kmh / Fraction(sig.factor))
                hi = J1939_SPEED_MAX_RAW
            elif name == "Motion_Status":
                status_input = given["int"]
                continue  # depends on the frame's Saturated bit: below
            elif "q32" in given:
                want = round_half_away(Fraction(given["q32"], Q32) / Fraction(sig.factor) - Fraction(sig.offset))
            else:
                want = given["int"]
            if want > hi or want < lo:
                saturated = True
                want = hi if want > hi else lo
            got = decoded[name]
            counts["checked_signals"] += 1
            phys = Fraction(want) * Fraction(sig.factor) + Fraction(sig.offset)
            if got.raw_value != want or Fraction(got.phys_value) != phys:
                problem("mismatches", "%s: %s decoded raw %s (%s), expected raw %s (%s) from %s" % (where, name, got.raw_value, got.phys_value, want, float(phys), given))
        if status_input is not None:
            if status_input > 0xFF:
                saturated = True
            want = (status_input & 0xFF) | (0x08 if saturated else 0)
            counts["checked_signals"] += 1
            if decoded["Motion_Status"].raw_value != want:
                problem("mismatches", "%s: Motion_Status %02X, expected %02X" % (where, decoded["Motion_Status"].raw_value, want))
        if prefix is not None:
            counts["checked_signals"] += 1
            if decoded[prefix + "_Saturated"].raw_value != int(saturated):
                problem("mismatches", "%s: %s_Saturated %d, expected %d" % (where, prefix, decoded[prefix + "_Saturated"].raw_value, saturated))

    for p in problems:
        print("can-decode: " + p, file=sys.stderr)
    print("can-decode frames=%d ids=%s counter_gaps=%d crc_errors=%d mismatches=%d unknown_ids=%d range_errors=%d "
          "saturated_frames=%d checked_signals=%d%s" % (
              counts["frames"], ",".join(sorted(ids)), counts["counter_gaps"], counts["crc_errors"],
              counts["mismatches"], counts["unknown_ids"], counts["range_errors"], counts["saturated_frames"],
              counts["checked_signals"], "" if expected is not None else " (no expectations: consistency only)"))
    failing = ["counter_gaps", "crc_errors", "mismatches", "range_errors"]
    if not args.ignore_unknown:
        failing.append("unknown_ids")
    bad = sum(counts[k] for k in failing)
    return 0 if counts["frames"] > 0 and bad == 0 else 1


if __name__ == "__main__":
    sys.exit(main())

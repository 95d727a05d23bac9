#!/usr/bin/python3
"""Convert a oneaxis log (docs/log-format.md v1) into the binary feed of oneaxis-bench.elf.

Only what reaches the core is kept, in log order (time stamps never decrease; ties keep
file order, which is the app's timing rule):
  A <index> <code>   -> b'A' + u32 index (LE) + u16 code (LE)
  N <sentence>       -> b'N' + u8 len + bytes   (the image appends CR LF)
  U <hex pairs>      -> b'U' + u8 len + bytes   (split into parts of at most 255)
and a final b'Z'; with profile (an oa_vehicle_t number) the feed starts with b'P' + u8 profile,
which the image applies with oa_app_vehicle_config. Usage: feed.py LOG FEED
"""
import struct
import sys


def convert(log_path, feed_path, profile=None):
    counts = {"A": 0, "N": 0, "U": 0}
    with open(log_path, "r", encoding="ascii") as log, open(feed_path, "wb") as out:
        if profile is not None:
            out.write(b"P" + bytes([profile]))
        first = log.readline().rstrip("\r\n")
        if first != "#oneaxis-log 1":
            sys.exit("%s: not a oneaxis log v1 (first line %r)" % (log_path, first))
        for lineno, line in enumerate(log, start=2):
            line = line.rstrip("\r\n")
            if not line or line.startswith("#"):
                continue
            parts = line.split(" ", 2)
            if len(parts) < 3:
                sys.exit("%s:%d: malformed record" % (log_path, lineno))
            kind, rest = parts[1], parts[2]
            if kind == "A":
                index, code = rest.split(" ")
                out.write(b"A" + struct.pack("<IH", int(index), int(code)))
            elif kind == "N":
                data = rest.encode("ascii")
                if not 1 <= len(data) <= 255:
                    sys.exit("%s:%d: NMEA line of %d bytes" % (log_path, lineno, len(data)))
                out.write(b"N" + bytes([len(data)]) + data)
            elif kind == "U":
                data = bytes.fromhex(rest)
                for i in range(0, len(data), 255):
                    part = data[i:i + 255]
                    out.write(b"U" + bytes([len(part)]) + part)
            else:
                continue
            counts[kind] += 1
        out.write(b"Z")
    return counts


if __name__ == "__main__":
    if len(sys.argv) != 3:
        sys.exit("usage: feed.py LOG FEED")
    c = convert(sys.argv[1], sys.argv[2])
    print("feed: %d samples, %d lines, %d raw records" % (c["A"], c["N"], c["U"]))

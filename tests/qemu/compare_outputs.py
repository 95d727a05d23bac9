#!/usr/bin/python3
"""Compare the serial output of the host run and of the QEMU image, sentence by sentence.

Every sentence must be byte-identical, in the same order; the report counts them per
type (for the stand-in app: $OASIS = one per sample with every Q32 state in hex, $OASIL =
one per received GPS line with its stamp). Exit 1 at the first difference, printing both.
Usage: compare_outputs.py HOST_OUT QEMU_OUT [--min-sentences N]
"""
import argparse
import collections
import sys


def sentences(path):
    with open(path, "rb") as f:
        data = f.read()
    if data and not data.endswith(b"\n"):
        print("compare: %s ends in a partial sentence" % path)
    return data.split(b"\r\n")[:-1] if data.endswith(b"\r\n") else data.split(b"\r\n")


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("host")
    ap.add_argument("qemu")
    ap.add_argument("--min-sentences", type=int, default=1)
    args = ap.parse_args()
    host, qemu = sentences(args.host), sentences(args.qemu)
    kinds = collections.Counter()
    for i, (h, q) in enumerate(zip(host, qemu)):
        if h != q:
            print("compare: FAIL at sentence %d:\n  host: %s\n  qemu: %s" % (i, h.decode(errors="replace"),
                                                                          q.decode(errors="replace")))
            return 1
        kinds[h.split(b",", 1)[0].decode(errors="replace")] += 1
    if len(host) != len(qemu):
        print("compare: FAIL: host wrote %d sentences, qemu %d" % (len(host), len(qemu)))
        return 1
    if len(host) < args.min_sentences:
        print("compare: FAIL: only %d sentences (want >= %d)" % (len(host), args.min_sentences))
        return 1
    print("compare: %d sentences identical (%s)" % (len(host), ", ".join("%s=%d" % kv for kv in sorted(kinds.items()))))
    return 0


if __name__ == "__main__":
    sys.exit(main())

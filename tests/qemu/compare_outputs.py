#!/usr/bin/python3
"""Compare the host run and the QEMU image: the serial output sentence by sentence, and
(with --solutions) the full-precision solution after every sample, line by line.

Every sentence and every solution line must be byte-identical, in the same order; the
report counts sentences per type and the solution values compared. Exit 1 at the first
difference, printing both.
Usage: compare_outputs.py HOST_OUT QEMU_OUT [--min-sentences N] [--solutions HOST_SOL QEMU_SOL]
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


def compare_solutions(host_path, qemu_path, min_lines):
    host = open(host_path).read().splitlines()
    qemu = open(qemu_path).read().splitlines()
    for i, (h, q) in enumerate(zip(host, qemu)):
        if h != q:
            print("compare: FAIL: solution after sample %d differs:\n  host: %s\n  qemu: %s" % (i, h, q))
            return 1
    if len(host) != len(qemu) or len(host) < min_lines:
        print("compare: FAIL: %d host solutions, %d qemu (want >= %d)" % (len(host), len(qemu), min_lines))
        return 1
    values = sum(len(h.split()) - 1 for h in host)
    print("compare: %d per-sample solutions identical (%d values: tick, speed, distance, bias, bias rate, "
          "speed and distance sigma in Q32, status)" % (len(host), values))
    return 0


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("host")
    ap.add_argument("qemu")
    ap.add_argument("--min-sentences", type=int, default=1)
    ap.add_argument("--solutions", nargs=2, metavar=("HOST_SOL", "QEMU_SOL"))
    args = ap.parse_args()
    if args.solutions:
        status = compare_solutions(*args.solutions, args.min_sentences)
        if status:
            return status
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

#!/usr/bin/python3
"""Issue 14 items 6 and 8: what `oneaxis replay` makes of bad and of endless logs.

  log_reader.py --oneaxis BIN --work DIR --clean LOG [--case NAME]...

Item 6 (each: a clear error naming the file and line and the reason, exit 1, no summary; or
a counted skip with --lenient; every --json output must parse as strict JSON):
  meta-9k        9 KB of comments before the M records: gps_latency_ms 400 is used (the figures
                 equal the unpadded log's), and sample_rate_hz 0 is refused
  meta-late      M gps_latency_ms after the first A record: refused with its line
  cr-only        a log with CR-only line ends: refused at line 1
  header-junk    '#oneaxis-log 1xyz': refused at line 1
  nul-record     a NUL inside an A record: refused (strict); one malformed record (lenient)
  t-inf          'T inf 0 0': refused (strict); skipped and counted, the JSON valid (lenient)
Item 8 (memory does not grow with the log; no timed asserts):
  rss            peak RSS (wait4) of replaying a 3000 s and a 30000 s drive: within +20 MB
  sparse         a 2 GB sparse file, and a header followed by 2 GB of zeros: refused, peak RSS
                 under 50 MB (before: the whole file was read into memory)
  dev-zero       /dev/zero itself; a header then endless zeros through a pipe (strict and
                 lenient): refused after reading a bounded number of bytes (< 8 MiB)
"""
import argparse
import json
import os
import re
import subprocess
import sys

CASES = ["meta-9k", "meta-late", "cr-only", "header-junk", "nul-record", "t-inf", "rss", "sparse", "dev-zero"]
MB = 1024 * 1024


def strict_json(text):
    """json.loads that refuses NaN/Infinity (Python accepts them by default; JSON does not)."""
    def bad(c):
        raise ValueError(f"not JSON: {c}")
    return json.loads(text, parse_constant=bad)


def replay(a, path, *opts, stdin=None):
    """(rc, stdout, stderr, max RSS in KB) of one replay."""
    p = subprocess.Popen([a.oneaxis, "replay", path, "--quiet", *opts], stdin=stdin, stdout=subprocess.PIPE,
                         stderr=subprocess.PIPE, text=True)
    out, err = p.communicate()
    return p.returncode, out, err, None


TIME = "/usr/bin/time"  # GNU time (tools/deps.sh): the replay's own peak RSS


def replay_rss(a, path, *opts):
    """(rc, stdout, stderr, peak RSS in KB). Through GNU time, whose small process is what the
    replay is forked from; wait4's ru_maxrss of a child of this script would start at this
    Python's own RSS (a forked child keeps its parent's high-water mark through exec)."""
    cmd = [a.oneaxis, "replay", path, "--quiet", *opts]
    rss_file = os.path.join(a.work, "rss.txt")
    use_time = os.access(TIME, os.X_OK)
    if use_time:
        cmd = [TIME, "-f", "%M", "-o", rss_file] + cmd
    p = subprocess.Popen(cmd, stdout=subprocess.PIPE, stderr=subprocess.PIPE)
    out = p.stdout.read()
    err = p.stderr.read()
    _, status, ru = os.wait4(p.pid, 0)
    rc = os.waitstatus_to_exitcode(status)
    kb = ru.ru_maxrss
    if use_time:
        with open(rss_file) as f:
            kb = int(f.read().split()[-1])
    return rc, out.decode(errors="replace"), err.decode(errors="replace"), kb


class Failed(Exception):
    pass


def expect(cond, msg):
    if not cond:
        raise Failed(msg)


def expect_refused(rc, out, err, path, line, what):
    where = f"{path}:{line}:" if line is not None else f"{path}:"
    expect(rc == 1, f"exit {rc}, expected 1 (stderr: {err.strip()[:200]})")
    expect(out == "", f"a summary was printed: {out[:200]}")
    expect(where in err and re.search(what, err), f"stderr lacks '{where}' and /{what}/: {err.strip()[:300]}")
    print(f"  refused: {err.strip().splitlines()[0][:160]}")


def write(path, lines):
    with open(path, "w", newline="") as f:
        f.writelines(lines)


def figures(js):
    d = dict(js)
    for k in ("file", "wall_s", "cpu_s"):
        d.pop(k, None)
    return d


def case_meta_9k(a, clean):
    padding = [f"# a comment line of about thirty bytes, number {i:04d}\n" for i in range(200)]
    expect(sum(len(x) for x in padding) > 9000, "padding under 9 KB")
    lat = [clean[0]] + [x.replace("0 M gps_latency_ms 2000", "0 M gps_latency_ms 400") for x in clean[1:]]
    plain, padded = os.path.join(a.work, "lat400.log"), os.path.join(a.work, "lat400-9k.log")
    write(plain, lat)
    write(padded, [lat[0]] + padding + lat[1:])
    rc1, o1, e1, _ = replay(a, plain, "--json")
    rc2, o2, e2, _ = replay(a, padded, "--json")
    expect(rc1 == 0 and rc2 == 0, f"replays failed: {e1} {e2}")
    f1, f2 = figures(strict_json(o1)), figures(strict_json(o2))
    rc0, o0, _, _ = replay(a, a.clean, "--json")
    f0 = figures(strict_json(o0))
    expect(f1 != f0, "latency 400 changes nothing: the test would not see it ignored")
    expect(f1 == f2, "after 9 KB of comments the latency 400 was not used (figures differ from the unpadded log)")
    print(f"  latency 400 after {sum(len(x) for x in padding)} bytes of comments: used "
          f"(v_rss {f2['v_rss_mps']} as unpadded, 2000 ms: {f0['v_rss_mps']})")
    bad = os.path.join(a.work, "rate0-9k.log")
    rate_line = next(i for i, x in enumerate(clean) if x.startswith("0 M sample_rate_hz"))
    lines = [clean[0]] + padding + [x.replace("0 M sample_rate_hz 10", "0 M sample_rate_hz 0") for x in clean[1:]]
    write(bad, lines)
    rc, out, err, _ = replay(a, bad, "--json")
    expect_refused(rc, out, err, bad, len(padding) + rate_line + 1, "sample_rate_hz 0 is outside")


def case_meta_late(a, clean):
    first_a = next(i for i, x in enumerate(clean) if " A " in x)
    lines = clean[:first_a + 1] + ["0 M gps_latency_ms 400\n"] + clean[first_a + 1:]
    path = os.path.join(a.work, "meta-late.log")
    write(path, lines)
    rc, out, err, _ = replay(a, path, "--json")
    expect_refused(rc, out, err, path, first_a + 2, "must be at time 0 before the first A")


def case_cr_only(a, clean):
    path = os.path.join(a.work, "cr-only.log")
    write(path, [x.replace("\n", "\r") for x in clean])
    for lenient in ([], ["--lenient"]):
        rc, out, err, _ = replay(a, path, "--json", *lenient)
        expect_refused(rc, out, err, path, 1, "CR")


def case_header_junk(a, clean):
    path = os.path.join(a.work, "header-junk.log")
    write(path, ["#oneaxis-log 1xyz\n"] + clean[1:])
    rc, out, err, _ = replay(a, path, "--json")
    expect_refused(rc, out, err, path, 1, "bad header line")


def first_record(clean, kind):
    return next(i for i, x in enumerate(clean) if f" {kind} " in x and not x.startswith("0 "))


def case_nul_record(a, clean):
    i = first_record(clean, "A")
    t, _, idx, code = clean[i].split()
    lines = list(clean)
    lines[i] = f"{t} A {idx} {code}\0garbage\n"
    path = os.path.join(a.work, "nul-record.log")
    write(path, lines)
    rc, out, err, _ = replay(a, path, "--json")
    expect_refused(rc, out, err, path, i + 1, "0x00")
    rc, out, err, _ = replay(a, path, "--json", "--lenient")
    expect(rc == 0, f"lenient exit {rc}: {err}")
    js = strict_json(out)
    expect(js["rejected_records"] == 1, f"lenient: rejected {js['rejected_records']}")
    rc, out, err, _ = replay(a, path, "--lenient")
    expect(rc == 0 and "malformed 1" in out, f"the summary does not count it: {out}")
    print("  lenient: 1 malformed record counted (JSON rejected_records, summary 'malformed 1')")


def case_t_inf(a, clean):
    i = first_record(clean, "T")
    t = clean[i].split()[0]
    lines = list(clean)
    lines[i] = f"{t} T inf 0 0\n"
    path = os.path.join(a.work, "t-inf.log")
    write(path, lines)
    rc, out, err, _ = replay(a, path, "--json")
    expect_refused(rc, out, err, path, i + 1, "malformed T record")
    rc, out, err, _ = replay(a, path, "--json", "--lenient")
    expect(rc == 0, f"lenient exit {rc}: {err}")
    js = strict_json(out)
    expect(js["rejected_records"] == 1, f"rejected {js['rejected_records']}")
    print(f"  lenient: skipped and counted, JSON valid (v_err_max_mps {js['v_err_max_mps']})")


def case_rss(a, clean):
    rss = {}
    for secs in (3000, 30000):
        path = os.path.join(a.work, f"long-{secs}.log")
        subprocess.run([a.oneaxis, "simulate", "--scenario", "car-highway", "--seconds", str(secs), "-o", path],
                       check=True)
        size = os.path.getsize(path)
        rc, out, err, kb = replay_rss(a, path, "--json")
        os.remove(path)
        expect(rc == 0, f"replay of {secs} s failed: {err}")
        js = strict_json(out)
        rss[secs] = kb
        print(f"  {secs} s drive: {size / MB:.1f} MB log, {js['samples']} samples, peak RSS {kb / 1024:.1f} MB")
    grow = (rss[30000] - rss[3000]) / 1024
    print(f"  10x longer log: peak RSS {grow:+.1f} MB")
    expect(grow < 20.0, f"peak RSS grew by {grow:.1f} MB for a 10x longer log (bound +20 MB)")


def case_sparse(a, clean):
    sparse = os.path.join(a.work, "sparse-2g.log")
    with open(sparse, "wb") as f:
        f.truncate(2 * 1024 * MB)
    hdr = os.path.join(a.work, "header-sparse-2g.log")
    with open(hdr, "wb") as f:
        f.write(b"#oneaxis-log 1\n")
        f.truncate(2 * 1024 * MB)
    try:
        rc, out, err, kb = replay_rss(a, sparse)
        expect_refused(rc, out, err, sparse, 1, "not a oneaxis log")
        expect(kb < 50 * 1024, f"peak RSS {kb / 1024:.1f} MB for a file refused at its first line")
        print(f"  2 GB sparse file: peak RSS {kb / 1024:.1f} MB")
        for lenient, what in (([], "0x00"), (["--lenient"], "longer than")):
            rc, out, err, kb = replay_rss(a, hdr, *lenient)
            expect_refused(rc, out, err, hdr, 2, what)
            expect(kb < 50 * 1024, f"peak RSS {kb / 1024:.1f} MB")
            print(f"  header + 2 GB of zeros{' (lenient)' if lenient else ''}: peak RSS {kb / 1024:.1f} MB")
    finally:
        os.remove(sparse)
        os.remove(hdr)


def feed_zeros(a, *opts):
    """Header then zeros into replay's stdin until it stops reading; bytes written."""
    p = subprocess.Popen([a.oneaxis, "replay", "/dev/stdin", "--quiet", *opts], stdin=subprocess.PIPE,
                         stdout=subprocess.PIPE, stderr=subprocess.PIPE)
    written, cap, chunk = 0, 64 * MB, bytes(64 * 1024)
    try:
        p.stdin.write(b"#oneaxis-log 1\n")
        while written < cap:
            p.stdin.write(chunk)
            written += len(chunk)
        p.stdin.close()
    except BrokenPipeError:
        pass
    out, err = p.communicate()
    return p.returncode, out.decode(errors="replace"), err.decode(errors="replace"), written


def case_dev_zero(a, clean):
    rc, out, err, _ = replay(a, "/dev/zero")
    expect_refused(rc, out, err, "/dev/zero", 1, "not a oneaxis log")
    for lenient, what in (([], "0x00"), (["--lenient"], "longer than")):
        rc, out, err, n = feed_zeros(a, *lenient)
        expect_refused(rc, out, err, "/dev/stdin", 2, what)
        print(f"  header + endless zeros{' (lenient)' if lenient else ''}: refused after at most "
              f"{n / MB:.2f} MiB written into the pipe")
        expect(n < 8 * MB, f"{n / MB:.1f} MiB read before refusing")


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--oneaxis", required=True)
    ap.add_argument("--work", required=True)
    ap.add_argument("--clean", required=True, help="a simulated log with T records (car-highway)")
    ap.add_argument("--case", action="append", choices=CASES)
    a = ap.parse_args()
    os.makedirs(a.work, exist_ok=True)
    with open(a.clean, newline="") as f:
        clean = f.readlines()
    passed = failed = 0
    for name in a.case or CASES:
        print(f"{name}:")
        try:
            globals()["case_" + name.replace("-", "_")](a, clean)
            passed += 1
        except Failed as e:
            print(f"  FAIL: {e}")
            failed += 1
    print(f"log-reader: {passed} passed, {failed} failed")
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main())

#!/usr/bin/python3
"""run_record.py - the logger keeps what it recorded (issue 14 item 9).

    run_record.py --oneaxis BIN --work DIR [--case NAME]... [--seed N] [--list]

Each case runs `oneaxis run` live on this machine: the GPS on a pty (os.openpty, raw), fed
from a simulated drive (an epoch every 0.5 s), the ADC from an IIO-shaped file tree whose
code changes every 100 ms (atomic renames), --record and --nmea-out. Then the record is
replayed with the real `oneaxis replay` (strict, the default) and compared with what the
live run printed. Every check counts records, samples or bytes; none measures time.

Cases:
  kill9     ROUNDS runs killed with SIGKILL at a seeded random moment (1.0..4.0 s). Each
            record replays strictly; it holds at least the samples the live core had put
            out as $POAX minus 10 (at most 1 s lost); the replay's first $POAX sentences
            equal the live ones. Then PREFIXES random byte prefixes of each record (power
            cut at any byte) replay strictly too, with at most the one cut line counted
            (truncated <= 1) and every whole record before it read.
  sighup    the record renamed and SIGHUP sent (logrotate), later SIGHUP with nothing
            renamed, then SIGTERM: exit 0 with the summary (hups=2 reopens=1); both files
            replay; their A indices run on without a gap or a repeat to the run's samples.
  rotate    --record-max-mb 0.001 --record-rotate-s 1: several files, each at most 1000
            bytes, each starting with the header, each replaying; A indices contiguous
            over the files; an existing record at the path is kept (renamed aside), never
            overwritten.
  crcrlf    every line ends in CR CR LF: the replay of the record counts what the live
            core counted (epochs, lines and sentences rejected, samples) and gives the
            same $POAX bytes; record failures=0.
  diskfull  the record's file size limited to 500 bytes (RLIMIT_FSIZE, SIGXFSZ ignored: a
            full disk's EFBIG) until a second after it is full, then lifted (prlimit): one message when writes
            fail, one when they work again, write_failures > 0, dropped=0, and the record
            replays strictly with every sample 0..n-1: nothing lost, the cut line completed.
  garbage   valid epochs between seeded garbage: non-printable lines (NUL, 0xFF, ESC),
            bare CR, LF-only lines, 300-byte runs without LF, '!' lines, empty lines; the
            same comparison as crcrlf.

Prints "run-record CASE: ... OK|FAIL (...)" per case and "run-record: N passed, M failed".
"""
import argparse
import json
import os
import random
import re
import signal
import subprocess
import sys
import time
import tty

CASES = ["kill9", "sighup", "rotate", "crcrlf", "garbage", "diskfull", "diskfull_exit"]


class Fail(Exception):
    pass


def check(cond, msg):
    if not cond:
        raise Fail(msg)


def checksum_line(body):
    c = 0
    for ch in body.encode():
        c ^= ch
    return "$%s*%02X" % (body, c)


class Drive:
    """The simulated drive: its NMEA lines grouped by epoch, and its ADC codes."""

    def __init__(self, oneaxis, work):
        self.log = os.path.join(work, "sim.log")
        if not os.path.exists(self.log):
            tmp = "%s.%d" % (self.log, os.getpid())  # cases may run in parallel: publish it whole
            subprocess.run([oneaxis, "simulate", "--scenario", "car-level", "--seconds", "40", "-o", tmp],
                           check=True, stdout=subprocess.DEVNULL)
            os.replace(tmp, self.log)
        self.epochs = []
        self.codes = []
        last_s = None
        with open(self.log) as f:
            for line in f:
                parts = line.rstrip("\n").split(" ", 2)
                if len(parts) < 3:
                    continue
                if parts[1] == "A":
                    self.codes.append(int(parts[2].split()[1]))
                elif parts[1] == "N":
                    s = int(parts[0]) // 1000000
                    if s != last_s:
                        self.epochs.append([])
                        last_s = s
                    self.epochs[-1].append(parts[2])


def openpty_usable(held):
    """os.openpty, but not /dev/pts/0: on the build machine something outside the project makes
    reads of that one return EOF about a second after it is created (bytes written to its master
    are never read: seen without oneaxis or gpsd running), which would look like lost bytes. The
    pairs skipped are kept open in `held` so no later pty (the run's --gps-pty) gets that number."""
    while True:
        m, s = os.openpty()
        if os.ttyname(s) != "/dev/pts/0":
            return m, s
        held.append((m, s))


class Live:
    """One `oneaxis run` with its pty and IIO tree."""

    def __init__(self, oneaxis, work, name, extra=()):
        self.dir = os.path.join(work, name)
        subprocess.run(["rm", "-rf", self.dir], check=True)
        self.iio = os.path.join(self.dir, "iio:device0")
        os.makedirs(self.iio)
        self.set_code(2048)
        with open(os.path.join(self.iio, "in_voltage_scale"), "w") as f:
            f.write("1.220703125\n")
        self.held = []
        self.master, self.slave = openpty_usable(self.held)
        tty.setraw(self.slave)  # no CR->LF, no echo, before the first byte (run sets raw too)
        os.set_blocking(self.master, False)
        self.rec = os.path.join(self.dir, "run.rec")
        self.nmea = os.path.join(self.dir, "live.nmea")
        self.err = os.path.join(self.dir, "run.err")
        self.extra = list(extra)
        self.oneaxis = oneaxis
        self.proc = None

    def set_code(self, code):
        tmp = os.path.join(self.iio, ".raw.tmp")
        with open(tmp, "w") as f:
            f.write("%d\n" % code)
        os.replace(tmp, os.path.join(self.iio, "in_voltage0_raw"))

    def start(self, preexec=None):
        cmd = [self.oneaxis, "run", "--uart", os.ttyname(self.slave), "--baud", "4800", "--adc",
               os.path.join(self.iio, "in_voltage0_raw"), "--record", self.rec, "--nmea-out", self.nmea] + self.extra
        self.errf = open(self.err, "w")
        self.proc = subprocess.Popen(cmd, stdout=subprocess.DEVNULL, stderr=self.errf, preexec_fn=preexec)
        for _ in range(100):  # the record exists once every device is open
            if os.path.exists(self.rec) or self.proc.poll() is not None:
                break
            time.sleep(0.05)
        check(self.proc.poll() is None, "run exited at start: %s" % open(self.err).read()[-400:])

    def send(self, data):
        """Write to the pty master; drain what the run writes to the receiver."""
        view = memoryview(data)
        while len(view) > 0:
            try:
                n = os.write(self.master, view)
                view = view[n:]
            except BlockingIOError:
                time.sleep(0.01)
            self.drain()

    def drain(self):
        try:
            while os.read(self.master, 4096):
                pass
        except (BlockingIOError, OSError):
            pass

    def feed(self, drive, seconds, ending=b"\r\n", garbage=None, stop=None):
        """An epoch every 5 steps, a new ADC code every step; a step is 100 ms (at least: a loaded
        machine stretches it, the content stays the same), `seconds` x 10 steps."""
        k = 0
        while k < int(round(seconds * 10)) and (stop is None or not stop()):
            if k % 5 == 0:
                e = drive.epochs[(k // 5) % len(drive.epochs)]
                for line in e:
                    self.send(line.encode() + ending)
                    if garbage is not None:
                        self.send(garbage())
            self.set_code(drive.codes[k % len(drive.codes)])
            k += 1
            time.sleep(0.1)

    def stop(self, sig=signal.SIGTERM):
        self.proc.send_signal(sig)
        rc = self.proc.wait(timeout=30)
        self.errf.close()
        os.close(self.master)
        os.close(self.slave)
        for m, s in self.held:
            os.close(m)
            os.close(s)
        return rc

    def summary(self):
        text = open(self.err).read()
        out = {}
        for m in re.finditer(r"^run: (.*)$", text, re.M):
            words = m.group(1).split()
            name = "wall" if "=" in words[0] else words[0]  # "run: wall_s=... samples=..."
            out[name] = dict(kv.split("=", 1) for kv in words if "=" in kv)
        return out, text


def replay(oneaxis, path, nmea_out=None):
    cmd = [oneaxis, "replay", path, "--quiet", "--json"]
    if nmea_out:
        cmd += ["--nmea-out", nmea_out]
    p = subprocess.run(cmd, stdout=subprocess.PIPE, stderr=subprocess.PIPE)
    # exit 3: a few seconds of record have no figures (said in one line); the replay itself ran
    ok = p.returncode == 0 or (p.returncode == 3 and b"no figures: " in p.stderr)
    check(ok, "strict replay of %s: exit %d: %s" % (path, p.returncode, p.stderr.decode()[-300:]))
    return json.loads(p.stdout)


def poax(path):
    with open(path, "rb") as f:
        return [l for l in f.read().split(b"\n") if l.startswith(b"$POAX,")]


def a_indices(path):
    idx = []
    with open(path, "rb") as f:
        for line in f.read().split(b"\n"):
            p = line.split(b" ")
            if len(p) == 4 and p[1] == b"A":
                idx.append(int(p[2]))
    return idx


def case_kill9(a, drive, rng):
    worst_lost, cut_seen, prefixes = 0, 0, 0
    for r in range(a.rounds):
        live = Live(a.oneaxis, a.work, "kill9-%d" % r)
        live.start()
        moment = rng.uniform(1.0, 4.0)
        live.feed(drive, moment)
        rc = live.stop(signal.SIGKILL)
        check(rc == -signal.SIGKILL, "round %d: run did not die of SIGKILL (rc %d)" % (r, rc))
        live_poax = poax(live.nmea)
        rep_nmea = os.path.join(live.dir, "replay.nmea")
        j = replay(a.oneaxis, live.rec, rep_nmea)
        samples = j["core"]["samples"]
        lost = len(live_poax) - samples
        worst_lost = max(worst_lost, lost)
        check(lost <= 10, "round %d: killed at %.2f s: the record has %d samples, the live core put out %d $POAX "
              "(more than 1 s lost)" % (r, moment, samples, len(live_poax)))
        rep_poax = poax(rep_nmea)
        n = min(len(rep_poax), len(live_poax)) - 1  # the replay's last one follows its end-of-log flush
        check(n > 0 and rep_poax[:n] == live_poax[:n], "round %d: the replay's $POAX differ from the live ones" % r)
        # power cut at any byte: every prefix replays to its last whole record
        data = open(live.rec, "rb").read()
        head = data.index(b"oneaxis-run\n") + len(b"oneaxis-run\n")
        cut = os.path.join(live.dir, "cut.rec")
        for _ in range(a.prefixes):
            k = rng.randrange(head, len(data) + 1)
            with open(cut, "wb") as f:
                f.write(data[:k])
            jc = replay(a.oneaxis, cut)
            whole = data[:k].count(b"\n")
            partial = 0 if k == 0 or data[k - 1:k] == b"\n" else 1
            want = sum(1 for l in data[:k].split(b"\n")[:whole] if re.match(rb"^\d+ A ", l))
            check(jc["rejected_records"] == partial, "prefix %d of %s: %d records skipped, want %d" %
                  (k, live.rec, jc["rejected_records"], partial))
            check(jc["core"]["samples"] == want, "prefix %d: %d samples replayed, %d whole A records" %
                  (k, jc["core"]["samples"], want))
            cut_seen += partial
            prefixes += 1
    return "%d runs killed at random moments: every record replays strictly, at most %d samples behind the " \
           "live $POAX; %d random prefixes (%d cut mid-line) replay to their last whole record" % (
               a.rounds, worst_lost, prefixes, cut_seen)


def case_sighup(a, drive, rng):
    live = Live(a.oneaxis, a.work, "sighup")
    live.start()
    live.feed(drive, 1.5)
    moved = live.rec + ".moved"
    os.rename(live.rec, moved)
    live.proc.send_signal(signal.SIGHUP)
    live.feed(drive, 1.5)
    live.proc.send_signal(signal.SIGHUP)  # nothing moved: the same file goes on
    live.feed(drive, 1.0)
    rc = live.stop(signal.SIGTERM)
    s, text = live.summary()
    check(rc == 0, "exit %d after SIGHUP (the summary: %s)" % (rc, "core" in s))
    check("core" in s and "record" in s, "no summary after SIGHUP:\n" + text[-400:])
    rec = s["record"]
    check(rec["hups"] == "2" and rec["reopens"] == "1" and rec["files"] == "2",
          "record counters after two SIGHUPs: %s" % rec)
    i1, i2 = a_indices(moved), a_indices(live.rec)
    check(len(i1) > 0 and len(i2) > 0, "a file without samples: %d + %d" % (len(i1), len(i2)))
    allidx = i1 + i2
    check(allidx == list(range(len(allidx))), "A indices over the two files are not 0..n-1 without gaps")
    check(len(allidx) == int(s["wall"]["samples"]), "the files hold %d samples, the run took %s" %
          (len(allidx), s["wall"]["samples"]))
    j1, j2 = replay(a.oneaxis, moved), replay(a.oneaxis, live.rec)
    check(j1["rejected_records"] == 0 and j2["rejected_records"] == 0, "a cut line after SIGHUP/SIGTERM")
    nu = int(rec["n"]) + int(rec["u"])
    check(j1["nmea_lines"] + j2["nmea_lines"] + count_u(moved) + count_u(live.rec) == nu,
          "N+U records in the files differ from the %d written" % nu)
    return "SIGHUP after a rename: a new file, the old one complete (%d + %d samples, contiguous), " \
           "SIGHUP without a rename: the same file, SIGTERM: exit 0 and the summary" % (len(i1), len(i2))


def count_u(path):
    with open(path, "rb") as f:
        return sum(1 for l in f.read().split(b"\n") if re.match(rb"^\d+ U ", l))


def case_rotate(a, drive, rng):
    live = Live(a.oneaxis, a.work, "rotate", ["--record-max-mb", "0.001", "--record-rotate-s", "1"])
    with open(live.rec, "w") as f:  # a record of an earlier drive at the same path
        f.write("#oneaxis-log 1\n0 A 0 7\n")
    live.start()
    live.feed(drive, 4.0)
    rc = live.stop(signal.SIGTERM)
    s, text = live.summary()
    check(rc == 0, "exit %d" % rc)
    rec = s["record"]
    check(rec["kept"] == "1", "the existing record was not kept: %s" % rec)
    files = [os.path.join(live.dir, f) for f in os.listdir(live.dir) if f.startswith("run.rec")]
    old = [f for f in files if open(f).read() == "#oneaxis-log 1\n0 A 0 7\n"]
    check(len(old) == 1, "the earlier record is gone or was written into")
    files = [f for f in files if f not in old]
    check(len(files) >= 3 and int(rec["rotations"]) == len(files) - 1,
          "%d files, %s rotations" % (len(files), rec["rotations"]))
    chunks = []
    for f in files:
        data = open(f, "rb").read()
        check(len(data) <= 1000, "%s: %d bytes, over --record-max-mb 0.001" % (f, len(data)))
        check(data.startswith(b"#oneaxis-log 1\n") and b" M source oneaxis-run\n" in data[:64],
              "%s does not start with the header" % f)
        j = replay(a.oneaxis, f)
        check(j["rejected_records"] == 0, "%s: a cut line" % f)
        idx = a_indices(f)
        check(j["core"]["samples"] == len(idx), "%s: replay samples %d vs %d A" % (f, j["core"]["samples"], len(idx)))
        if idx:
            chunks.append(idx)
    allidx = [i for c in sorted(chunks) for i in c]
    check(allidx == list(range(len(allidx))) and len(allidx) == int(s["wall"]["samples"]),
          "A indices over the rotated files are not contiguous to the run's samples")
    return "%d files of <= 1000 bytes (size and age rotation), each replays, %d samples contiguous; the " \
           "earlier record kept" % (len(files), len(allidx))


def compare_live_replay(a, name, drive, ending, garbage):
    live = Live(a.oneaxis, a.work, name)
    live.start()
    live.feed(drive, 4.0, ending=ending, garbage=garbage)
    rc = live.stop(signal.SIGTERM)
    s, text = live.summary()
    check(rc == 0 and "core" in s, "exit %d:\n%s" % (rc, text[-400:]))
    rep_nmea = os.path.join(live.dir, "replay.nmea")
    j = replay(a.oneaxis, live.rec, rep_nmea)
    core = s["core"]
    diffs = []
    for k in ["samples", "epochs", "lines_rejected", "sentences_rejected", "uart_overruns"]:
        if int(core[k]) != j["core"][k]:
            diffs.append("%s live %s replay %d" % (k, core[k], j["core"][k]))
    check(not diffs, "the replay of the record does not see what the live core saw: " + ", ".join(diffs))
    check(s["record"]["failures"] == "0", "record failures=%s" % s["record"]["failures"])
    live_b, rep_b = open(live.nmea, "rb").read(), open(rep_nmea, "rb").read()
    check(live_b == rep_b, "serial output differs: live %d bytes, replay %d" % (len(live_b), len(rep_b)))
    check(int(core["epochs"]) > 0, "no epoch at all")
    return "live and replay: samples %s, epochs %s, lines_rejected %s, sentences_rejected %s; %d identical " \
           "serial bytes; record n=%s u=%s failures=0" % (core["samples"], core["epochs"], core["lines_rejected"],
                                                          core["sentences_rejected"], len(live_b),
                                                          s["record"]["n"], s["record"]["u"])


def case_crcrlf(a, drive, rng):
    return compare_live_replay(a, "crcrlf", drive, b"\r\r\n", None)


def case_garbage(a, drive, rng):
    def garbage():
        kind = rng.randrange(8)
        if kind == 0:
            return bytes(rng.randrange(256) for _ in range(rng.randrange(1, 60))) + b"\r\n"
        if kind == 1:
            return b"$GPTXT,01,01,02,\x00\xff\x1b[0m*00\r\n"
        if kind == 2:
            return b"$GPGSV,1,1,00*79\rjunk\r\n"  # bare CR inside
        if kind == 3:
            return checksum_line("GPTXT,01,01,02,LF only").encode() + b"\n"
        if kind == 4:
            return bytes(rng.choice(b"ABC$*,\x80\x00") for _ in range(300))  # a long run, no LF
        if kind == 5:
            return b"!AIVDM,1,1,,A,13aG?P0P00PD;88MD5MTDww@2<0L,0*23\r\n"
        if kind == 6:
            return b"\r\n\n"
        return b""
    return compare_live_replay(a, "garbage", drive, b"\r\n", garbage)


def case_diskfull(a, drive, rng):
    import resource
    live = Live(a.oneaxis, a.work, "diskfull")

    def limit():
        signal.signal(signal.SIGXFSZ, signal.SIG_IGN)  # ignored survives exec: EFBIG instead
        resource.setrlimit(resource.RLIMIT_FSIZE, (500, resource.RLIM_INFINITY))
    live.start(limit)
    live.feed(drive, 10.0, stop=lambda: os.path.getsize(live.rec) >= 500)  # until the "disk" is full
    live.feed(drive, 1.0)  # ... and a second more of records held in memory
    size_full = os.path.getsize(live.rec)
    check(size_full == 500, "the limit did not hold or was never reached: %d bytes" % size_full)
    resource.prlimit(live.proc.pid, resource.RLIMIT_FSIZE, (resource.RLIM_INFINITY, resource.RLIM_INFINITY))
    live.feed(drive, 1.5)
    rc = live.stop(signal.SIGTERM)
    s, text = live.summary()
    check(rc == 0, "exit %d" % rc)
    rec = s["record"]
    check(int(rec["write_failures"]) > 0 and rec["dropped"] == "0" and rec["failures"] == "0",
          "record counters: %s" % rec)
    check(text.count("bytes held in memory, retried") == 1 and text.count(": writing again") == 1,
          "one message when writes fail and one when they work again:\n" + text)
    j = replay(a.oneaxis, live.rec)
    idx = a_indices(live.rec)
    check(j["rejected_records"] == 0, "a cut line is left in the record")
    check(idx == list(range(len(idx))) and len(idx) == int(s["wall"]["samples"]),
          "samples lost: %d in the record, %s taken" % (len(idx), s["wall"]["samples"]))
    return "the file held at %d bytes (EFBIG) for a second, then %d bytes: %s failed writes, 0 dropped, all %d " \
           "samples in a record that replays strictly" % (size_full, os.path.getsize(live.rec),
                                                         rec["write_failures"], len(idx))


def case_diskfull_exit(a, drive, rng):
    """The disk stays full until the run ends: what is still held in memory is lost, and must be
    counted as dropped and said (issue 14's repeat attack: /dev/full gave dropped=0)."""
    live = Live(a.oneaxis, a.work, "diskfull_exit")
    live.rec = "/dev/full"  # every write fails with ENOSPC, to the end (a size limit would cut stderr too)
    live.start()
    live.feed(drive, 2.5)
    rc = live.stop(signal.SIGTERM)
    s, text = live.summary()
    check(rc == 0, "exit %d" % rc)
    rec = s["record"]
    check(int(rec["write_failures"]) > 0 and int(rec["dropped"]) > 0,
          "records held at exit not counted as dropped: %s" % rec)
    check("could not be written before exit" in text, "no message for the records lost at exit:\n" + text)
    return "--record /dev/full: %s failed writes, %s records dropped at exit and said" % (
        rec["write_failures"], rec["dropped"])


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--oneaxis")
    ap.add_argument("--work")
    ap.add_argument("--case", action="append")
    ap.add_argument("--seed", type=int, default=14)
    ap.add_argument("--rounds", type=int, default=5)
    ap.add_argument("--prefixes", type=int, default=40)
    ap.add_argument("--list", action="store_true")
    a = ap.parse_args()
    if a.list:
        print("\n".join(CASES))
        return 0
    os.makedirs(a.work, exist_ok=True)
    drive = Drive(a.oneaxis, a.work)
    passed = failed = 0
    for name in a.case or CASES:
        rng = random.Random("%d-%s" % (a.seed, name))
        try:
            msg = globals()["case_" + name](a, drive, rng)
            print("run-record %s: %s OK" % (name, msg))
            passed += 1
        except (Fail, subprocess.SubprocessError, OSError, KeyError, ValueError) as e:
            print("run-record %s: FAIL (%s: %s)" % (name, type(e).__name__, e))
            failed += 1
    print("run-record: %d passed, %d failed" % (passed, failed))
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main())

#!/usr/bin/python3
"""run_notify.py - `oneaxis run` under systemd's notify protocol (issue 15 item 4).

    run_notify.py --oneaxis BIN --work DIR --systemd 1|0 --with AUTO|ON|OFF

No systemd needed: this script is the service manager's end of the protocol, an AF_UNIX
datagram socket (abstract name) given to the run as NOTIFY_SOCKET, with SO_PASSCRED so each
message carries its sender's pid (what systemd's NotifyAccess=main checks). The run is live
on this machine as in tests/linux and tests/reliability: the GPS on a pty fed a simulated
drive (an epoch every 0.5 s), the ADC from an IIO-shaped file tree (tests/reliability/
run_record.py's harness).

Cases (counts and message contents, nothing timed):
  watchdog     WATCHDOG_USEC=1000000: READY=1 (with STATUS= naming the UART and ADC) is the
               first message; then WATCHDOG=1 messages, at least one over the 4 s fed; STOPPING=1
               last after SIGTERM; every message from the run's own pid; exit 0 and the summary
               line "run: notify ready=1 watchdog_interval_ms=500 watchdogs=N failures=0" with
               N the WATCHDOG=1 messages received; the core saw epochs.
  no-watchdog  no WATCHDOG_USEC: READY=1 and STOPPING=1, no WATCHDOG=1, watchdog_interval_ms=0.
  open-fails   --adc of a file that does not exist: the run exits non-zero naming it and sends
               nothing (no READY=1 before the inputs are open).
A build without libsystemd (--systemd 0) passes only if that was asked for (--with OFF): then
every case checks that nothing at all is sent and there is no notify summary line. With
--with AUTO and no libsystemd it fails: tools/deps.sh build installs libsystemd-dev.
Prints "run-notify CASE: ... OK" per case and "run-notify: N passed", or FAIL and exits 1.
"""
import argparse
import os
import re
import signal
import socket
import struct
import subprocess
import sys
import threading

here = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.path.join(here, "..", "reliability"))
import run_record as rr  # noqa: E402  (the live-run harness: pty, IIO tree, feed)


class Listener:
    """The manager's end: every datagram with its sender's pid, in arrival order."""

    def __init__(self, name):
        self.addr = "\0" + name
        self.sock = socket.socket(socket.AF_UNIX, socket.SOCK_DGRAM)
        self.sock.bind(self.addr)
        self.sock.setsockopt(socket.SOL_SOCKET, socket.SO_PASSCRED, 1)
        self.sock.settimeout(0.1)
        self.msgs = []
        self.done = False
        self.thread = threading.Thread(target=self.loop, daemon=True)
        self.thread.start()

    def env(self):
        return "@" + self.addr[1:]

    def loop(self):
        credsize = struct.calcsize("3i")
        while True:
            try:
                data, anc, _, _ = self.sock.recvmsg(4096, socket.CMSG_SPACE(credsize))
            except socket.timeout:
                if self.done:
                    return
                continue
            pid = None
            for level, kind, cdata in anc:
                if level == socket.SOL_SOCKET and kind == socket.SCM_CREDENTIALS:
                    pid = struct.unpack("3i", cdata[:credsize])[0]
            self.msgs.append((pid, data.decode(errors="replace")))

    def close(self):
        self.done = True  # the loop returns once the socket has been empty for 0.1 s
        self.thread.join()
        self.sock.close()
        return self.msgs


def notify_line(text):
    m = re.search(r"^run: notify ready=(\d+) watchdog_interval_ms=(\d+) watchdogs=(\d+) failures=(\d+)$", text, re.M)
    return tuple(int(x) for x in m.groups()) if m else None


def live_case(a, drive, name, watchdog_usec, seconds):
    os.environ.pop("WATCHDOG_USEC", None)
    os.environ.pop("WATCHDOG_PID", None)
    lis = Listener("oneaxis-run-notify-%d-%s" % (os.getpid(), name))
    os.environ["NOTIFY_SOCKET"] = lis.env()
    if watchdog_usec:
        os.environ["WATCHDOG_USEC"] = str(watchdog_usec)
    live = rr.Live(a.oneaxis, a.work, name)
    try:
        live.start()
        pid = live.proc.pid
        live.feed(drive, seconds)
    finally:
        rc = live.stop(signal.SIGTERM) if live.proc is not None else None
        msgs = lis.close()
        for k in ("NOTIFY_SOCKET", "WATCHDOG_USEC"):
            os.environ.pop(k, None)
    summary, text = live.summary()
    rr.check(rc == 0, "exit %s after SIGTERM: %s" % (rc, text[-300:]))
    line = notify_line(text)
    if not a.built:
        rr.check(msgs == [], "a build without libsystemd sent %r" % msgs[:3])
        rr.check(line is None, "a build without libsystemd printed a notify summary line")
        return "nothing sent (built without libsystemd)"
    rr.check(len(msgs) >= 2, "%d messages: %r" % (len(msgs), msgs))
    others = [m for m in msgs if m[0] != pid]
    rr.check(not others, "messages not from the run's pid %d: %r" % (pid, others[:3]))
    texts = [m[1] for m in msgs]
    ready = texts[0].split("\n")
    rr.check(ready[0] == "READY=1", "first message is not READY=1: %r" % texts[0])
    rr.check(len(ready) == 2 and ready[1].startswith("STATUS=running: uart /dev/pts/")
             and ready[1].endswith(", adc " + os.path.join(live.iio, "in_voltage0_raw")),
             "READY=1's STATUS= does not name the UART and ADC: %r" % texts[0])
    rr.check(texts[-1] == "STOPPING=1", "last message is not STOPPING=1: %r" % texts[-1])
    middle = texts[1:-1]
    rr.check(all(t == "WATCHDOG=1" for t in middle), "between READY and STOPPING: %r" % middle[:5])
    rr.check(texts.count("READY=1\n" + ready[1]) == 1, "READY=1 sent more than once")
    rr.check(line is not None, "no 'run: notify' summary line: %s" % text[-400:])
    ready_n, interval_ms, watchdogs, failures = line
    rr.check(ready_n == 1 and failures == 0, "summary: ready=%d failures=%d" % (ready_n, failures))
    rr.check(watchdogs == len(middle), "summary says watchdogs=%d, %d received" % (watchdogs, len(middle)))
    rr.check(int(summary["core"]["epochs"]) > 0, "the core saw no epochs")
    if watchdog_usec:
        rr.check(interval_ms == watchdog_usec // 2000, "watchdog_interval_ms=%d for WATCHDOG_USEC=%d"
                 % (interval_ms, watchdog_usec))
        rr.check(len(middle) >= 1, "no WATCHDOG=1 in %g s of a %d ms interval" % (seconds, interval_ms))
    else:
        rr.check(interval_ms == 0 and not middle, "WATCHDOG=1 without WATCHDOG_USEC: %d" % len(middle))
    return "READY=1, %d x WATCHDOG=1 (interval %d ms), STOPPING=1, all from pid %d; core epochs=%s" % (
        len(middle), interval_ms, pid, summary["core"]["epochs"])


def case_open_fails(a):
    lis = Listener("oneaxis-run-notify-%d-open" % os.getpid())
    held = []
    m, s = rr.openpty_usable(held)
    missing = os.path.join(a.work, "no-such-iio", "in_voltage0_raw")
    env = dict(os.environ, NOTIFY_SOCKET=lis.env(), WATCHDOG_USEC="1000000")
    p = subprocess.run([a.oneaxis, "run", "--uart", os.ttyname(s), "--adc", missing, "--seconds", "2"],
                       env=env, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, timeout=30)
    msgs = lis.close()
    for fd in [m, s] + [x for pair in held for x in pair]:
        os.close(fd)
    err = p.stderr.decode()
    rr.check(p.returncode != 0, "exit 0 with an absent ADC")
    rr.check(missing in err, "the error does not name the ADC: %r" % err)
    rr.check(msgs == [], "sent %r before its inputs were open" % msgs)
    return "exit %d, %r, nothing sent" % (p.returncode, err.strip().splitlines()[0])


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--oneaxis", required=True)
    ap.add_argument("--work", required=True)
    ap.add_argument("--systemd", type=int, required=True, help="1 when the build links libsystemd")
    ap.add_argument("--with", dest="with_", default="AUTO", help="ONEAXIS_WITH_SYSTEMD of the build")
    a = ap.parse_args()
    a.built = a.systemd == 1
    if not a.built and a.with_.upper() != "OFF":
        print("run-notify: FAIL this build has no sd_notify: libsystemd-dev was not found at configure time "
              "(tools/deps.sh build installs it; ONEAXIS_WITH_SYSTEMD=OFF builds without it on purpose)")
        return 1
    os.makedirs(a.work, exist_ok=True)
    drive = rr.Drive(a.oneaxis, a.work)
    cases = [("watchdog", lambda: live_case(a, drive, "watchdog", 1000000, 4.0)),
             ("no-watchdog", lambda: live_case(a, drive, "no-watchdog", 0, 1.5)),
             ("open-fails", lambda: case_open_fails(a))]
    failed = 0
    for name, fn in cases:
        try:
            print("run-notify %s: %s OK" % (name, fn()))
        except (rr.Fail, subprocess.SubprocessError, OSError) as e:
            print("run-notify %s: FAIL %s" % (name, e))
            failed += 1
        sys.stdout.flush()
    print("run-notify: %d passed, %d failed" % (len(cases) - failed, failed))
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main())

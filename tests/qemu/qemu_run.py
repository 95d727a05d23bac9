#!/usr/bin/python3
"""Run the STM32 image on QEMU netduino2 and talk to it over TCP chardevs.

  -serial 0 -> USART1 (GPS receiver: NMEA bytes in)
  -serial 1 -> USART2 (output sentences: captured to --out)
  -serial 2 -> USART3 (HIL sample feed and status lines, hal/stm32f2/hil_feed.h)

Modes:
  hil  feed a oneaxis log (docs/log-format.md v1: A samples, N lines, U raw bytes) in lockstep: the NMEA bytes that follow
       sample k go out only after the board acknowledged k ("A k"), and each sample record
       carries the count of GPS bytes before it, so the board sees exactly the host's order.
  adc  the image samples its (emulated) ADC; wait for --samples output lines, then stop it
       and check the sample rate against the emulated clock.
Both end with "E" and read the board's "#END ..." line; QEMU then exits through
semihosting with the board's status. Every run is under a timeout.
"""
import argparse
import os
import socket
import subprocess
import sys
import threading
import time

WINDOW = 8  # sample records in flight (the board's USART3 ring holds 256 bytes)


class Capture(threading.Thread):
    def __init__(self, conn):
        super().__init__(daemon=True)
        self.conn, self.data, self.lock = conn, bytearray(), threading.Lock()

    def run(self):
        while True:
            try:
                chunk = self.conn.recv(65536)
            except OSError:
                return
            if not chunk:
                return
            with self.lock:
                self.data += chunk

    def count(self, prefix):
        with self.lock:
            return self.data.count(b"\n" + prefix)


class LineReader:
    def __init__(self, conn):
        self.conn, self.buf = conn, b""

    def readline(self, deadline):
        while b"\n" not in self.buf:
            left = deadline - time.monotonic()
            if left <= 0:
                raise TimeoutError("no line from USART3 (got %r)" % self.buf[-80:])
            self.conn.settimeout(left)
            chunk = self.conn.recv(4096)
            if not chunk:
                raise EOFError("USART3 closed (QEMU exited?) after %r" % self.buf[-80:])
            self.buf += chunk
        line, self.buf = self.buf.split(b"\n", 1)
        return line.decode("ascii", "replace").strip()


def log_records(path):
    """(kind, payload) in file order: ("A", code) or ("B", GPS bytes) from N and U records."""
    with open(path, "rb") as f:
        header = f.readline().rstrip(b"\r\n")
        if header != b"#oneaxis-log 1":
            raise ValueError("%s: not a oneaxis log v1 (first line %r)" % (path, header))
        for n, raw in enumerate(f, 2):
            line = raw.rstrip(b"\r\n")
            if not line or line.startswith(b"#"):
                continue
            parts = line.split(b" ", 2)
            if len(parts) < 3:
                raise ValueError("%s:%d: not a log record" % (path, n))
            kind = parts[1]
            if kind == b"A":
                yield "A", int(parts[2].split(b" ")[1])
            elif kind == b"N":
                yield "B", parts[2] + b"\r\n"
            elif kind == b"U":
                yield "B", bytes.fromhex(parts[2].decode())


def parse_end(line):
    fields = {}
    for item in line.split()[1:]:
        k, _, v = item.partition("=")
        fields[k] = int(v)
    return fields


def check_adc(args, fields, output):
    """The ADC path ran at the sample rate, end to end: one conversion per TIM2 tick
    (the first tick only starts one), as many samples as the emulated clock allows, and
    every sample reached the output."""
    ticks, samples, emu_s = fields["ticks"], fields["samples"], fields["emu_ns"] / 1e9
    rate = ticks / emu_s if emu_s > 0 else 0.0
    print("qemu: adc: %d TIM2 ticks in %.3f s emulated = %.4f Hz; %d samples converted and processed"
          % (ticks, emu_s, rate, samples))
    ok = True
    if samples < args.samples or samples != ticks - 1:
        print("qemu: FAIL: samples %d, ticks %d (want samples = ticks - 1 >= %d)" % (samples, ticks, args.samples))
        ok = False
    if abs(rate - args.rate_hz) > args.rate_hz * 0.01:
        print("qemu: FAIL: tick rate %.4f Hz, want %.1f Hz +-1%%" % (rate, args.rate_hz))
        ok = False
    app_samples = fields.get("app_samples", -1)
    print("qemu: adc: the app processed %d of them" % app_samples)
    if not samples - 1 <= app_samples <= samples:
        print("qemu: FAIL: the app processed %d samples of %d converted" % (app_samples, samples))
        ok = False
    sentences = output.count(b"\n" + args.sample_prefix.encode())
    print("qemu: adc: %d %s sentences for %d samples" % (sentences, args.sample_prefix, samples))
    if sentences < args.samples or sentences > samples:
        print("qemu: FAIL: the output does not follow the samples")
        ok = False
    return 0 if ok else 1


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--qemu", default="qemu-system-arm")
    ap.add_argument("--elf", required=True)
    ap.add_argument("--mode", choices=("hil", "adc"), required=True)
    ap.add_argument("--events")
    ap.add_argument("--out", required=True)
    ap.add_argument("--samples", type=int, default=600)
    ap.add_argument("--sample-prefix", default="$POAX,",
                    help="adc mode: the output sentence written once per sample")
    ap.add_argument("--timeout", type=float, default=60.0)
    ap.add_argument("--costs", help="hil mode: write 'index cost' per sample (TIM5 counts = instructions)")
    ap.add_argument("--solutions", help="hil mode: write the board's full-precision solution after each sample")
    ap.add_argument("--inject-bad", type=int, default=0, metavar="N",
                    help="hil mode: send N malformed records among the samples; the board must count each "
                         "(hil_rejected), lose nothing else, and exit with status 1")
    ap.add_argument("--rate-hz", type=float, default=10.0, help="adc mode: the expected sample rate")

    args = ap.parse_args()
    deadline = time.monotonic() + args.timeout

    listeners, ports = [], []
    for _ in range(3):
        s = socket.socket()
        s.bind(("127.0.0.1", 0))
        s.listen(1)
        listeners.append(s)
        ports.append(s.getsockname()[1])
    cmd = ["timeout", "%d" % int(args.timeout + 5), args.qemu, "-M", "netduino2", "-nographic",
           "-monitor", "none", "-icount", "shift=0,sleep=off",
           "-semihosting-config", "enable=on,target=native", "-kernel", args.elf]
    for p in ports:
        cmd += ["-serial", "tcp:127.0.0.1:%d,nodelay=on" % p]  # no Nagle: lockstep is latency-bound
    qemu = subprocess.Popen(cmd, stdin=subprocess.DEVNULL)
    conns = []
    try:
        for s in listeners:
            s.settimeout(max(1.0, deadline - time.monotonic()))
            conn = s.accept()[0]
            conn.setsockopt(socket.IPPROTO_TCP, socket.TCP_NODELAY, 1)
            conns.append(conn)
        gps, out, hil = conns
        capture = Capture(out)
        capture.start()
        reader = LineReader(hil)
        ready = reader.readline(deadline)
        want = "#HIL READY" if args.mode == "hil" else "#ADC READY"
        if ready != want:
            raise RuntimeError("expected %r, got %r" % (want, ready))
        t0 = time.monotonic()
        sent_samples = acked = gps_bytes = 0

        costs, solutions = [], []

        def wait_ack():
            nonlocal acked
            line = reader.readline(deadline)
            parts = line.split()
            if len(parts) < 3 or parts[0] != "A" or parts[1] != str(acked):
                raise RuntimeError("expected ack %d, got %r" % (acked, line))
            costs.append(int(parts[2]))
            solutions.append(" ".join([parts[1]] + parts[3:]))
            acked += 1

        if args.mode == "hil":
            bad_left = args.inject_bad
            for kind, payload in log_records(args.events):
                if kind == "A" and bad_left > 0 and sent_samples % 7 == 3:
                    hil.sendall((b"S 99999 0\n", b"X\n", b"S 12\n")[bad_left % 3])
                    bad_left -= 1
                if kind == "A":
                    while sent_samples - acked >= WINDOW:
                        wait_ack()
                    hil.sendall(b"S %d %d\n" % (payload, gps_bytes))
                    sent_samples += 1
                else:
                    while acked < sent_samples:  # lockstep: bytes after sample k follow its ack
                        wait_ack()
                    gps.sendall(payload)
                    gps_bytes += len(payload)
            while acked < sent_samples:
                wait_ack()
        else:
            prefix = args.sample_prefix.encode()
            while capture.count(prefix) < args.samples:
                if time.monotonic() > deadline:
                    raise TimeoutError("only %d %s sentences" % (capture.count(prefix), args.sample_prefix))
                time.sleep(0.01)
        hil.sendall(b"E\n")
        end = reader.readline(deadline)
        if not end.startswith("#END"):
            raise RuntimeError("expected #END, got %r" % end)
        status = qemu.wait(timeout=max(1.0, deadline - time.monotonic()))
        wall = time.monotonic() - t0
        capture.join(timeout=2.0)
        os.makedirs(os.path.dirname(os.path.abspath(args.out)), exist_ok=True)
        with open(args.out, "wb") as f:
            f.write(bytes(capture.data))
        fields = parse_end(end)
        print(end)
        print("qemu: mode=%s exit=%d wall=%.2fs samples_sent=%d gps_bytes=%d out_bytes=%d"
              % (args.mode, status, wall, sent_samples, gps_bytes, len(capture.data)))
        if args.inject_bad:
            if status != 1 or fields["hil_rejected"] != args.inject_bad:
                print("qemu: FAIL: %d bad records sent, board counted %d and exited %d (want the count and 1)"
                      % (args.inject_bad, fields["hil_rejected"], status))
                return 1
            print("qemu: %d bad records counted (hil_rejected), exit status 1 as it must" % args.inject_bad)
        elif status != 0:
            print("qemu: FAIL: board exit status %d (a loss counter is non-zero)" % status)
            return 1
        if costs:
            ordered = sorted(costs)
            print("qemu: sample step cost (TIM5 counts = instructions): min=%d median=%d max=%d mean=%.0f over %d samples"
                  % (ordered[0], ordered[len(ordered) // 2], ordered[-1], sum(costs) / len(costs), len(costs)))
            if args.costs:
                with open(args.costs, "w") as f:
                    f.writelines("%d %d\n" % kv for kv in enumerate(costs))
            if args.solutions:
                with open(args.solutions, "w") as f:
                    f.writelines(s + "\n" for s in solutions)
        if args.mode == "hil" and (fields["samples"] != sent_samples or fields["gps_rx"] != gps_bytes):
            print("qemu: FAIL: board took %d samples / %d GPS bytes, host sent %d / %d"
                  % (fields["samples"], fields["gps_rx"], sent_samples, gps_bytes))
            return 1
        if args.mode == "adc":
            return check_adc(args, fields, bytes(capture.data))
        return 0
    finally:
        for c in conns:
            c.close()
        for s in listeners:
            s.close()
        if qemu.poll() is None:
            qemu.kill()
            qemu.wait()


if __name__ == "__main__":
    sys.exit(main())

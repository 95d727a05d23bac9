#!/usr/bin/python3
"""run_options.py - `oneaxis run`'s option layer (issue 15 item 2), with the real binary.

    run_options.py --oneaxis BIN --work DIR CASE...

Cases (each prints "run-options: CASE: ..." and the script "run-options: N passed, 0 failed"):
  table      the option table: --help has one line per option of the table (the core's too:
             --strategy, --window, --gate ... shared with replay), none over 120 columns, each
             number's range and unit shown; --opt=value is --opt value; a value outside its range
             is refused naming the option, the value and the range ("--latency-s 9: above 4 s");
             abbreviations and unknown options are refused; replay takes the same core option with
             the same message.
  config     --config FILE: comments, blank lines, every kind of key (text, number, choice,
             flag yes/no), the command line overriding the file; --print-config says where each
             value came from (file FILE:LINE / command line / default); its output read back by
             --config gives the same key = value lines (round trip, twice); errors name
             FILE:LINE and the reason (unknown key, bad value, twice, not key = value, a
             command-line-only key, a flag not yes/no), exit 2, nothing run.
  receivers  the live loop on a pty (tests/reliability/run_record.py's harness) for each
             --receiver: garmin writes the set-up ($PGRMO, $PGRMC1) to the receiver, ublox and
             generic write nothing to it; a ublox or generic record carries its latency as
             `0 M gps_latency_ms N` and replays; --print-config shows each one's latency and rate;
             --close-on-velocity is refused for a receiver without $PGRMV.
  adc        a 16-bit IIO channel taken for 12 bits: its scale file makes the run refuse at start
             with one line naming --adc-bits 16; without one every value is rejected, said once
             as it happens, and the run exits 1 with the hint; with --adc-bits 16 the samples
             are taken; the channel's own in_voltage_scale sets the full scale (2.56 V here),
             --adc-scale-mv overrides it, the image's default part (5 V / 4096) keeps its exact
             figure; a non-default converter's record says so (M adc_bits, adc_vref_uv,
             adc_zero_g_uv) and replays to the live output byte for byte; a 0 g output outside the range is refused with one line.
"""
import argparse
import os
import re
import subprocess
import sys
import time

here = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.path.join(here, "..", "reliability"))
import run_record as rr  # noqa: E402  (the live-run harness: pty, IIO tree)

failures = []


def expect(cond, msg):
    if not cond:
        raise AssertionError(msg)


def run(a, *args, stdin=None):
    return subprocess.run([a.oneaxis, *args], capture_output=True, text=True, input=stdin, timeout=60)


def active(text):
    """The key = value lines of a --print-config output, comments dropped."""
    out = []
    for line in text.splitlines():
        body = re.sub(r"(^|\s)#.*$", "", line).strip()
        if body:
            k, v = [x.strip() for x in body.split("=", 1)]
            out.append((k, v))
    return out


def case_table(a):
    p = run(a, "run", "--help")
    expect(p.returncode == 0, "run --help: exit %d" % p.returncode)
    lines = p.stdout.splitlines()
    expect(not [l for l in lines if len(l) > 120], "lines over 120 columns")
    opts = [l.split()[0] for l in lines if l.startswith("  -")]
    for o in ("--config", "--print-config", "--uart", "--receiver", "--latency-s", "--adc-bits", "--adc-scale-mv",
              "--adc-offset-v", "--vehicle", "--strategy", "--window", "--gate", "--zupt", "--latency-est",
              "--asf-est", "--dead-reckon", "--gps-pty", "--help"):
        expect(opts.count(o) == 1, "run --help: %d lines for %s" % (opts.count(o), o))
    expect("--gyro" not in opts and "--outage" not in opts, "run lists replay-only --gyro/--outage")
    text = p.stdout
    expect("the receiver's velocity latency; 0..4 s" in text, "--latency-s: no range in its help line")
    expect(re.search(r"--receiver garmin\|ublox\|generic\s+.*only garmin is sent the set-up", text),
           "--receiver: the help does not say only garmin gets the set-up")
    expect("OA_LS_WINDOW_DEFAULT_S" in text and "OA_GPS_LATENCY_MS" in text, "defaults do not name the image's macros")
    # --opt=value, and the checks with their messages
    pc1 = run(a, "run", "--print-config", "--latency-s=0.5", "--window=5")
    pc2 = run(a, "run", "--print-config", "--latency-s", "0.5", "--window", "5")
    expect(pc1.returncode == 0 and pc1.stdout == pc2.stdout, "--opt=value differs from --opt value")
    expect(("latency-s", "0.5") in active(pc1.stdout), "latency-s 0.5 not in force: %s" % pc1.stdout)
    bad = [
        (("--latency-s", "9"), "--latency-s 9: above 4 s (0..4 s)"),
        (("--latency-s", "-1"), "--latency-s -1: below 0 s (0..4 s)"),
        (("--latency-s", "2s"), "--latency-s 2s: not a number (0..4 s)"),
        (("--adc-bits", "20"), "--adc-bits 20: above 16 bits (8..16 bits)"),
        (("--adc-bits", "12.5"), "--adc-bits 12.5: a whole number of bits 8..16"),
        (("--receiver", "sirf"), "--receiver sirf: unknown receiver 'sirf' (one of garmin|ublox|generic)"),
        (("--window", "0"), "--window 0: below 1 s (1..60 s)"),
        (("--strategy", "fastest"), "unknown strategy 'fastest'"),
        (("--zupt=yes",), "option --zupt takes no value"),
        (("--latency",), "unknown option '--latency'"),
        (("--adc-bit", "16"), "unknown option '--adc-bit' (--adc-bits? names are not abbreviated)"),
        (("--gyro",), "unknown option '--gyro'"),
        (("--receiver",), "option --receiver needs a value"),
        (("--vehicle", "car", "--strategy", "rls"), "--vehicle and --strategy exclude each other"),
    ]
    for args, msg in bad:
        p = run(a, "run", "--uart", "/dev/null", "--adc", "/dev/null", *args)
        expect(p.returncode == 2 and msg in p.stderr and p.stdout == "",
               "run %s: exit %d, %r (want %r)" % (" ".join(args), p.returncode, p.stderr, msg))
    p = run(a, "replay", "x.log", "--window", "0")
    expect(p.returncode == 2 and "--window 0: below 1 s (1..60 s)" in p.stderr, "replay's --window message differs")
    return "%d options listed, %d refusals checked, --opt=value the same" % (len(opts), len(bad))


def case_config(a):
    os.makedirs(a.work, exist_ok=True)
    cfg = os.path.join(a.work, "board.conf")
    with open(cfg, "w") as f:
        f.write("# a board with a u-blox receiver\n"
                "\n"
                "uart = /dev/ttyS1\n"
                "adc=/sys/bus/iio/devices/iio:device0/in_voltage3_raw\n"
                "receiver = ublox   # its velocity: RMC\n"
                "latency-s = 0.2\n"
                "vehicle = ultralight\n"
                "zupt = yes\n"
                "dead-reckon = no\n"
                "gate = 5\n"
                "record = drive#1.log\n")
    p = run(a, "run", "--config", cfg, "--print-config", "--gate", "6")
    expect(p.returncode == 0, "--config --print-config: exit %d %s" % (p.returncode, p.stderr))
    got = dict(active(p.stdout))
    want = {"uart": "/dev/ttyS1", "adc": "/sys/bus/iio/devices/iio:device0/in_voltage3_raw", "receiver": "ublox",
            "latency-s": "0.2", "vehicle": "ultralight", "zupt": "yes", "dead-reckon": "no", "gate": "6",
            "record": "drive#1.log"}
    expect(got == want, "in force: %s, want %s" % (got, want))
    lines = {l.split("=")[0].strip().lstrip("# "): l for l in p.stdout.splitlines() if "=" in l}
    expect(lines["uart"].endswith("# file %s:3" % cfg), "uart's source: %r" % lines["uart"])
    expect(lines["receiver"].endswith("# file %s:5" % cfg), "receiver's source: %r" % lines["receiver"])
    expect(lines["gate"].endswith("# command line"), "gate's source (the command line overrides): %r" % lines["gate"])
    expect(lines["baud"].startswith("# baud = 9600") and "default: receiver ublox" in lines["baud"],
           "baud: %r" % lines["baud"])
    expect(lines["window"].startswith("# window =") and "default" in lines["window"], "window: %r" % lines["window"])
    # round trip: what --print-config printed, read back by --config, twice
    back = os.path.join(a.work, "back.conf")
    with open(back, "w") as f:
        f.write(p.stdout)
    p2 = run(a, "run", "--config", back, "--print-config")
    expect(p2.returncode == 0 and active(p2.stdout) == active(p.stdout),
           "round trip differs: %s\n---\n%s" % (p.stdout, p2.stdout + p2.stderr))
    expect("# file %s:" % back in p2.stdout, "the round trip's sources do not name the file")
    back2 = os.path.join(a.work, "back2.conf")
    with open(back2, "w") as f:
        f.write(p2.stdout)
    p3 = run(a, "run", "--config", back2, "--print-config")
    expect(active(p3.stdout) == active(p.stdout), "second round trip differs")
    # errors: FILE:LINE and the reason, exit 2
    errors = [
        ("uart = /dev/ttyS1\nwindow = 0\n", 2, "window = 0: below 1 s (1..60 s)"),
        ("# c\nbogus = 1\n", 2, "unknown key 'bogus'"),
        ("receiver = sirf\n", 1, "receiver = sirf: unknown receiver 'sirf' (one of garmin|ublox|generic)"),
        ("gate = 5\n\ngate = 6\n", 3, "'gate' given twice (first at line 1)"),
        ("uart /dev/ttyS1\n", 1, "'uart /dev/ttyS1': not a 'key = value' line"),
        ("config = other.conf\n", 1, "'config' is a command-line option only"),
        ("zupt = maybe\n", 1, "zupt = maybe: a flag is yes or no"),
        ("latency-s = \n", 1, "latency-s = : no value"),
        ("--uart = /dev/ttyS1\n", 1, "unknown key '--uart'"),
        ("close-on-velocity = yes\nreceiver = generic\n", 0, "--close-on-velocity closes an epoch on its $PGRMV"),
    ]
    for text, line, msg in errors:
        bad = os.path.join(a.work, "bad.conf")
        with open(bad, "w") as f:
            f.write(text)
        p = run(a, "run", "--config", bad, "--print-config")
        where = "%s:%d: " % (bad, line) if line else ""
        expect(p.returncode == 2 and (where + msg) in p.stderr and p.stdout == "",
               "config %r: exit %d, %r (want %r)" % (text, p.returncode, p.stderr, where + msg))
    p = run(a, "run", "--config", os.path.join(a.work, "absent.conf"))
    expect(p.returncode == 1 and "absent.conf: No such file" in p.stderr, "absent config: %r" % p.stderr)
    return "%d keys from file and command line, sources right, round trip x2 identical, %d errors with FILE:LINE" % (
        len(want), len(errors))


def pty_run(a, receiver):
    """A 2 s live run with --receiver; what it wrote to the receiver, its exit and summary."""
    extra = ["--seconds", "2"] + (["--receiver", receiver] if receiver else [])
    live = rr.Live(a.oneaxis, a.work, "rx-" + (receiver or "default"), extra)
    live.start()
    sent = b""
    end = time.time() + 10
    while live.proc.poll() is None and time.time() < end:
        try:
            sent += os.read(live.master, 4096)
        except (BlockingIOError, OSError):
            time.sleep(0.05)
    rc = live.proc.wait(timeout=30)
    try:
        sent += os.read(live.master, 4096)
    except (BlockingIOError, OSError):
        pass
    live.errf.close()
    for fd in (live.master, live.slave):
        os.close(fd)
    for m, s in live.held:
        os.close(m)
        os.close(s)
    return rc, sent, open(live.err).read(), live.rec


def case_receivers(a):
    os.makedirs(a.work, exist_ok=True)
    seen = {}
    for receiver in (None, "garmin", "ublox", "generic"):
        rc, sent, err, rec = pty_run(a, receiver)
        name = receiver or "default"
        expect(rc == 0, "%s: run exit %d: %s" % (name, rc, err[-300:]))
        # the record says the latency it ran with when it is not the image's, and replays with it
        head = open(rec).read().splitlines()[:3]
        lat = {"ublox": 150, "generic": 400}.get(receiver)
        want = ["0 M gps_latency_ms %d" % lat] if lat else []
        expect([l for l in head if " M gps_latency_ms " in l] == want, "%s: record head %r" % (name, head))
        p = run(a, "replay", rec, "--quiet", "--json")
        expect(p.returncode in (0, 3) and '"samples": ' in p.stdout, "%s: replay of the record: exit %d %s" % (
            name, p.returncode, p.stderr[-300:]))
        setup = b"$PGRMO," in sent and b"$PGRMC1," in sent
        if receiver in (None, "garmin"):
            expect(setup, "%s: no Garmin set-up written to the receiver (%r)" % (name, sent[:200]))
        else:
            expect(sent == b"", "%s: %d bytes written to a non-Garmin receiver: %r" % (name, len(sent), sent[:200]))
        seen[name] = len(sent)
    for receiver, lat, baud in (("garmin", "2", "4800"), ("ublox", "0.15", "9600"), ("generic", "0.4", "4800")):
        p = run(a, "run", "--receiver", receiver, "--print-config")
        lines = {l.split("=")[0].strip().lstrip("# "): l for l in p.stdout.splitlines() if "=" in l}
        expect(lines["latency-s"].startswith("# latency-s = %s " % lat), "%s latency: %r" % (receiver,
                                                                                           lines["latency-s"]))
        expect(lines["baud"].startswith("# baud = %s " % baud), "%s baud: %r" % (receiver, lines["baud"]))
        expect(("set-up ($PGRMO/$PGRMC1) %s" % ("sent at start" if receiver == "garmin" else "not sent")) in p.stdout,
               "%s: the set-up line" % receiver)
    p = run(a, "run", "--uart", "/dev/null", "--adc", "/dev/null", "--receiver", "ublox", "--close-on-velocity")
    expect(p.returncode == 2 and "which a ublox receiver does not send" in p.stderr, "ublox + --close-on-velocity")
    return "set-up bytes written: %s (garmin only)" % ", ".join("%s %d" % kv for kv in seen.items())


def iio_run(a, name, raw, scale, *opts, seconds="1"):
    d = os.path.join(a.work, name)
    subprocess.run(["rm", "-rf", d], check=True)
    os.makedirs(d)
    with open(os.path.join(d, "in_voltage0_raw"), "w") as f:
        f.write("%d\n" % raw)
    if scale is not None:
        with open(os.path.join(d, "in_voltage_scale"), "w") as f:
            f.write(scale + "\n")
    p = subprocess.run([a.oneaxis, "run", "--uart", "/dev/ptmx", "--adc", os.path.join(d, "in_voltage0_raw"),
                        "--seconds", seconds, "--nmea-out", os.path.join(d, "out.nmea"), *opts],
                       capture_output=True, text=True, timeout=60)
    m = re.search(r"^run: adc (.*)$", p.stderr, re.M)
    adc = dict(kv.split("=", 1) for kv in m.group(1).split() if "=" in kv) if m else {}
    return p, adc


def case_adc(a):
    os.makedirs(a.work, exist_ok=True)
    # a 16-bit channel (5 V / 65536 per code) taken for the image's 12 bits: its scale says so at start
    p, adc = iio_run(a, "adc16-scale-as-12", 40000, "0.076293945")
    expect(p.returncode == 1 and "full scale 0.312496 V (the channel's scale, 12 bits)" in p.stderr
           and "gives 5.0 V at 16 bits: --adc-bits 16?" in p.stderr and len(p.stderr.strip().splitlines()) == 1,
           "16-bit scale as 12 bits: exit %d, %r" % (p.returncode, p.stderr))
    # without a scale file, read as 12 bits: every value rejected, said once, exit 1 with the hint
    p, adc = iio_run(a, "adc16-as-12", 40000, None)
    said = [l for l in p.stderr.splitlines() if "a value outside 0..4095 (12-bit ADC, --adc-bits)" in l]
    expect(p.returncode == 1 and len(said) == 1, "16-bit as 12: exit %d, %r" % (p.returncode, p.stderr[-500:]))
    expect("no accelerometer sample accepted" in p.stderr and "--adc-bits 16" in p.stderr, "no hint: %r" % p.stderr)
    expect(int(adc["rejected"]) > 0 and adc["over_max"] == adc["rejected"], "adc counters: %s" % adc)
    # told it is 16 bits: taken; its scale is the image's 5 V full scale within the file's rounding
    p, adc = iio_run(a, "adc16", 40000, "0.076293945", "--adc-bits", "16")
    core = re.search(r"^run: core samples=(\d+)", p.stderr, re.M)
    expect(p.returncode == 0 and adc["rejected"] == "0" and core and int(core.group(1)) > 0,
           "16-bit with --adc-bits 16: exit %d %s %r" % (p.returncode, adc, p.stderr[-300:]))
    expect(adc["bits"] == "16" and adc["full_scale_uv"] == "5000000" and adc["scale_from"] == "channel",
           "16-bit full scale: %s" % adc)
    # a channel of another full scale (2.56 V over 16 bits): the channel's scale is used
    p, adc = iio_run(a, "adc16-256", 30000, "0.0390625", "--adc-bits", "16", "--adc-offset-v", "1.28")
    # (the HAL keeps the scale as whole nanovolts per code: 39062 of 39062.5, so 2559967 uV, 13 ppm low)
    expect(p.returncode == 0 and abs(int(adc["full_scale_uv"]) - 2560000) <= 66 and adc["zero_g_uv"] == "1280000",
           "2.56 V channel: exit %d %s %r" % (p.returncode, adc, p.stderr[-300:]))
    # its record says the converter (M adc_bits, adc_vref_uv, adc_zero_g_uv) and replays to the
    # live serial output byte for byte; without those keys the replay's differs
    d = os.path.join(a.work, "adc16-256")
    p, adc = iio_run(a, "adc16-256", 30000, "0.0390625", "--adc-bits", "16", "--adc-offset-v", "1.28",
                     "--record", os.path.join(a.work, "adc16-256.rec"), seconds="2")
    rec = os.path.join(a.work, "adc16-256.rec")
    live_out = os.path.join(d, "out.nmea")
    head = open(rec).read().splitlines()[:4]
    expect(head[1:] == ["0 M adc_bits 16", "0 M adc_vref_uv %s" % adc["full_scale_uv"], "0 M adc_zero_g_uv 1280000"],
           "record head: %r" % head)
    rep = os.path.join(a.work, "adc16-256.replay.nmea")
    p = run(a, "replay", rec, "--quiet", "--nmea-out", rep)
    expect(p.returncode in (0, 3) and open(rep, "rb").read() == open(live_out, "rb").read(),
           "the 16-bit record does not replay to the live output (exit %d)" % p.returncode)
    bare = os.path.join(a.work, "adc16-256.bare.rec")
    with open(rec) as f, open(bare, "w") as g:
        g.writelines(l for l in f if " M adc_" not in l)
    p = run(a, "replay", bare, "--quiet", "--nmea-out", rep)
    expect(open(rep, "rb").read() != open(live_out, "rb").read(), "the M adc keys change nothing")
    # the replay's checks of those keys: range, time 0, one value
    for body, msg in (("0 M adc_bits 20\n", ":2: M adc_bits '20': the ADC's resolution must be a whole number of "
                       "bits 8..16"),
                      ("0 M adc_vref_uv 5V\n", ":2: M adc_vref_uv '5V': the ADC's full scale must be"),
                      ("0 A 0 2048\n100000 M adc_bits 16\n", ":3: M adc_bits 16: it configures the core, so it must "
                       "be at time 0"),
                      ("0 M adc_bits 16\n0 M adc_bits 14\n", ":3: M adc_bits 14 contradicts 16 at line 2")):
        bad = os.path.join(a.work, "adc-meta.log")
        with open(bad, "w") as f:
            f.write("#oneaxis-log 1\n" + body + "200000 A 2 2048\n")
        p = run(a, "replay", bad, "--quiet")
        expect(p.returncode == 1 and (bad + msg) in p.stderr, "M keys %r: exit %d %r" % (body, p.returncode, p.stderr))
    # --adc-scale-mv overrides the channel's
    p, adc = iio_run(a, "adc-opt", 2000, "0.0390625", "--adc-scale-mv", "1.5")
    expect(p.returncode == 0 and adc["full_scale_uv"] == "6144000" and adc["scale_from"] == "option",
           "--adc-scale-mv: %s" % adc)
    # the image's part (5000 mV / 4096): the exact 5 V, as a replay of the record assumes
    p, adc = iio_run(a, "adc12", 2048, "1.220703125")
    expect(p.returncode == 0 and adc["full_scale_uv"] == "5000000" and adc["bits"] == "12", "12-bit: %s" % adc)
    # no scale file: the image's
    p, adc = iio_run(a, "adc-noscale", 2048, None)
    expect(p.returncode == 0 and adc["scale_from"] == "image", "no scale file: %s" % adc)
    # 0 g outside the ADC's range
    p, adc = iio_run(a, "adc-badzero", 2048, "0.0390625", "--adc-bits", "16", "--adc-offset-v", "3")
    expect(p.returncode == 1 and "the 0 g output must be inside the ADC's range" in p.stderr,
           "0 g above full scale: exit %d %r" % (p.returncode, p.stderr))
    return "16-bit: all rejected and exit 1 with the hint at 12 bits, taken with --adc-bits 16; scales from " \
           "channel/option/image as expected"


CASES = {"table": case_table, "config": case_config, "receivers": case_receivers, "adc": case_adc}


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--oneaxis", required=True)
    ap.add_argument("--work", required=True)
    ap.add_argument("cases", nargs="+", choices=sorted(CASES))
    a = ap.parse_args()
    a.work = os.path.abspath(a.work)
    passed = 0
    for c in a.cases:
        try:
            print("run-options: %s: %s" % (c, CASES[c](a)))
            passed += 1
        except AssertionError as e:
            print("run-options: FAIL %s: %s" % (c, e))
            failures.append(c)
    print("run-options: %d passed, %d failed" % (passed, len(failures)))
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())

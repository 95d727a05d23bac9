#!/usr/bin/python3
"""check_vm.py CONSOLE SECTION - judge one section of the VM's serial console.

run-vm.sh leaves the console with every in-guest test between
  @@OA-BEGIN name@@ ... @@OA-END name rc=N@@
Each check below reads its section's key=value lines and candump -L captures (parsed with
python-can's CanutilsLogReader, the real candump log reader) and fails with the reason.
"""
import json
import os
import re
import subprocess
import sys
import tempfile

import can


def section(console, name):
    text = open(console, encoding="utf-8", errors="replace").read()
    m = re.search(r"@@OA-BEGIN %s@@\n(.*?)@@OA-END %s rc=(-?\d+)[^@\n]*@@" % (re.escape(name), re.escape(name)),
                  text, re.S)
    if not m:
        sys.exit("FAIL: section %s not in %s (did the VM boot? see vm.boot)" % (name, console))
    # Kernel messages can land between lines; they start with "[  t.tttttt]".
    lines = [l for l in m.group(1).splitlines() if not re.match(r"^\[\s*\d+\.\d+\]", l)]
    return lines, int(m.group(2))


def keyvals(lines):
    kv = {}
    for line in lines:
        for k, v in re.findall(r"(\w+)=(\S*)", line):
            kv.setdefault(k, v)
    return kv


def frames(lines):
    """candump -L lines among lines, through python-can's reader."""
    dump = [l for l in lines if re.match(r"^\(\d+\.\d+\) \w+ [0-9A-F]+#", l)]
    with tempfile.NamedTemporaryFile("w", suffix=".log", delete=False) as f:
        f.write("\n".join(dump) + ("\n" if dump else ""))
        path = f.name
    try:
        return list(can.CanutilsLogReader(path))
    finally:
        os.unlink(path)


def after(lines, marker):
    return lines[lines.index(marker) + 1:] if marker in lines else []


def need(cond, why):
    if not cond:
        sys.exit("FAIL: " + why)


def index_of(msg):
    d = bytes(msg.data)
    idx = int.from_bytes(d[0:4], "little")
    need(int.from_bytes(d[4:8], "little") == (~idx & 0xFFFFFFFF), "payload check word wrong in %r" % msg)
    return idx


def check_can_tools(lines, rc):
    got = [(m.arbitration_id, m.is_extended_id, bytes(m.data).hex()) for m in frames(lines)]
    need(got == [(0x123, False, "deadbeef"), (0x1F334455, True, "1122334455667788")],
         "cansend->candump round trip gave %r" % got)
    return "cansend -> vcan0 -> candump: 2 frames as sent"


def check_can_hal_send(lines, rc):
    kv = keyvals(lines)
    need(rc == 0 and kv.get("sent") == "200" and kv.get("failures") == "0", "probe: %r rc=%d" % (kv, rc))
    msgs = frames(after(lines, "--- candump"))
    need(len(msgs) == 200, "candump saw %d frames, the HAL sent 200" % len(msgs))
    need(all(m.arbitration_id == 0x18FEF100 and m.is_extended_id and m.dlc == 8 for m in msgs),
         "wrong id/format among %r" % msgs[:3])
    idx = [index_of(m) for m in msgs]
    need(idx == list(range(200)), "frames out of order or missing: %r" % idx[:10])
    return "oa_linux_can_send: 200 extended frames 0x18FEF100, in order, payload intact"


def check_can_hal_errors(lines, rc):
    kv = keyvals([l for l in lines if l.startswith("sent=")])
    need(rc == 0 and kv.get("error_frames") == "3" and kv.get("bus_off") == "1",
         "error frames: %r rc=%d" % (kv, rc))
    text = "\n".join(lines)
    need("vcan0 is bus-off" in text and "vcan0 restarted after bus-off" in text,
         "bus-off / restart messages naming vcan0 missing")
    return "3 injected error frames counted, bus-off reported and cleared, naming vcan0"


def check_can_hal_downup(lines, rc):
    kv = keyvals([l for l in lines if "=" in l and not l.startswith("last_error")])
    sent, failures = int(kv["sent"]), int(kv["failures"])
    first, last, resumed = int(kv["first_fail"]), int(kv["last_fail"]), int(kv["resumed_at"])
    need(failures > 0 and sent + failures == 100, "sent %d + failed %d != 100" % (sent, failures))
    need(kv["down_events"] == "1" and resumed == last + 1 and last - first + 1 == failures,
         "failures not one contiguous run followed by recovery: %r" % kv)
    err = "\n".join(after(lines, "--- stderr"))
    need("can: vcan0: Network is down" in err and "can: vcan0 is back" in err,
         "down/back messages naming vcan0 missing: %r" % err)
    msgs = frames(after(lines, "--- candump after up"))
    idx = [index_of(m) for m in msgs]
    need(len(idx) > 0 and idx == list(range(idx[0], 100)) and idx[0] >= resumed,
         "frames after the link came back not contiguous up to the last: %r" % idx)
    return "link down mid-stream: %d frames failed (one message), resumed at frame %d, %d seen by candump after up" % (
        failures, resumed, len(idx))


def check_can_hal_appears(lines, rc):
    kv = keyvals([l for l in lines if l.startswith("sent=") or l.startswith("first_fail")])
    sent, failures, reopens = int(kv["sent"]), int(kv["failures"]), int(kv["reopens"])
    need(sent + failures == 150 and sent > 0 and failures > 0, "sent %d + failed %d" % (sent, failures))
    need(reopens >= 2 and int(kv["down_events"]) >= 2, "absent -> created -> deleted -> created: %r" % kv)
    text = "\n".join(lines)
    need("interface vcan2 does not exist" in text and "can: vcan2 is back" in text and "vcan2: No such device" in text,
         "messages naming vcan2 missing")
    idx = [index_of(m) for m in frames(after(lines, "--- candump after"))]
    need(len(idx) > 0 and idx == list(range(idx[0], 150)), "frames after re-creation not contiguous: %r" % idx)
    return "vcan2 absent at start, created, deleted, re-created: %d re-opens, %d sent, %d failed, %d seen after" % (
        reopens, sent, failures, len(idx))


def check_can_hal_absent(lines, rc):
    kv = keyvals(lines)
    text = "\n".join(lines)
    need(kv.get("open_rc") == "-9" and kv.get("send_rc") == "-9" and kv.get("failures") == "1",
         "absent interface: %r" % kv)
    need("interface vcan9 does not exist" in text, "message does not name vcan9")
    return "absent vcan9: OA_ERR_IO, message names it, the send is counted as a failure"


def check_can_hal_enobufs(lines, rc):
    kv = keyvals([l for l in lines if l.startswith("sent=")])
    sent, failures, backoffs = int(kv["sent"]), int(kv["failures"]), int(kv["enobufs_backoffs"])
    need(sent + failures == 100 and backoffs > 0, "no ENOBUFS back-off seen: %r" % kv)
    idx = [index_of(m) for m in frames(after(lines, "--- candump"))]
    need(len(idx) == sent and idx == sorted(idx), "candump saw %d frames (in order: %s), the HAL sent %d" % (
        len(idx), idx == sorted(idx), sent))
    return "device queue full (tbf): %d ENOBUFS back-offs, %d sent, %d failed, all sent frames on the bus in order" % (
        backoffs, sent, failures)


def check_gpio_pps(lines, rc):
    kv = keyvals([l for l in lines if l.startswith("rising_edges")])
    edges = [dict(re.findall(r"(\w+)=(\S+)", l)) for l in lines if l.startswith("edge=")]
    need(rc == 0 and kv.get("rising_edges") == "5" and kv.get("in_window") == "5" and len(edges) == 5,
         "PPS: %r rc=%d" % (kv, rc))
    for e in edges:
        ts, lo, hi = int(e["ts_ns"]), int(e["before_ns"]), int(e["after_ns"])
        need(lo <= ts <= hi, "edge %s timestamp %d outside [%d, %d]" % (e["edge"], ts, lo, hi))
    need(not any("unexpected_event" in l for l in lines), "a falling edge was reported")
    return "5 rising edges via gpio-sim, each kernel timestamp inside its injection window; no falling edges"


def check_gpio_led(lines, rc):
    pairs = re.findall(r"led_set=(\d) sim_value=(\d)", "\n".join(lines))
    need(rc == 0 and len(pairs) == 4 and all(a == b for a, b in pairs), "LED read-back: %r" % pairs)
    return "LED line set 1,0,1,0 and read back from gpio-sim's value file"


def check_can_encoded(lines, rc, frames_log, expect, dbc, decoder):
    kv = keyvals([l for l in lines if l.startswith("log_frames") or l.startswith("sent=")])
    capture = [l for l in after(lines, "--- candump") if re.match(r"^\(\d+\.\d+\) vcan0 ", l)]
    played = [l.split(" ", 1)[1] for l in open(frames_log).read().splitlines() if l.startswith("(")]
    need(rc == 0 and kv.get("sent") == str(len(played)) and kv.get("failures") == "0",
         "HAL sent %s of %d frames (rc=%d)" % (kv.get("sent"), len(played), rc))
    got = [l.split(" ", 1)[1] for l in capture]
    need(len(got) == len(played), "candump captured %d frames, the HAL sent %d" % (len(got), len(played)))
    first_diff = next((i for i, (a, b) in enumerate(zip(got, played)) if a != b), None)
    need(first_diff is None, "frame %s differs: %r vs %r" % (first_diff, got[first_diff] if first_diff is not None else "",
                                                        played[first_diff] if first_diff is not None else ""))
    with tempfile.NamedTemporaryFile("w", suffix=".log", delete=False) as f:
        f.write("\n".join(capture) + "\n")
        path = f.name
    try:
        res = subprocess.run([sys.executable, decoder, "--dbc", dbc, path, "--expect", expect],
                             capture_output=True, text=True)
    finally:
        os.unlink(path)
    summary = (res.stdout.strip().splitlines() or [""])[-1]
    need(res.returncode == 0, "DBC decode of the VM capture failed: %s %s" % (res.stdout, res.stderr))
    return "%d encoder frames through oa_linux_can and vcan0, byte-identical; %s" % (len(got), summary)


def between(lines, start, stop=None):
    out = after(lines, start)
    return out[:out.index(stop)] if stop in out else out


def dump_lines(lines):
    return [l for l in lines if re.match(r"^\(\d+\.\d+\) \w+ [0-9A-F]+#", l)]


def strip_time(lines):
    return [l.split(" ", 1)[1] for l in lines]


def stamps(lines):
    return [float(l[1:l.index(")")]) for l in lines]


def decode(decoder, dbc, dump):
    with tempfile.NamedTemporaryFile("w", suffix=".log", delete=False) as f:
        f.write("\n".join(dump) + "\n")
        path = f.name
    try:
        res = subprocess.run([sys.executable, decoder, "--dbc", dbc, path], capture_output=True, text=True)
    finally:
        os.unlink(path)
    summary = (res.stdout.strip().splitlines() or [""])[-1]
    need(res.returncode == 0, "DBC decode failed: %s %s" % (res.stdout[-2000:], res.stderr[-2000:]))
    return summary


def check_replay_can(lines, rc, oneaxis, dbc, decoder, nmea_check):
    need(rc == 0, "oneaxis replay --can failed rc=%d: %s" % (rc, "\n".join(between(lines, "--- stderr", "--- expected"))))
    js = json.loads(lines[0])
    expected = dump_lines(between(lines, "--- expected", "--- candump"))
    capture = dump_lines(after(lines, "--- candump"))
    kv = keyvals([l for l in lines if l.startswith("replay: can")])
    need(js["can_frames"] == len(expected) > 0, "replay counted %s frames, its --candump has %d" % (
        js["can_frames"], len(expected)))
    need(kv.get("sent") == str(len(expected)) and kv.get("failures") == "0", "HAL counters %r" % kv)
    need(strip_time(capture) == strip_time(expected), "capture (%d frames) differs from the replay's own --candump (%d)"
         % (len(capture), len(expected)))
    return "%d frames: vcan0 capture identical to the replay's own --candump; %s" % (
        len(capture), decode(decoder, dbc, capture))


def check_replay_realtime(lines, rc, oneaxis, dbc, decoder, nmea_check):
    # exit 3: sim3.log's 3 s have no figures (one 'no figures' line); the frames are what is checked
    need(rc == 0 or (rc == 3 and any("no figures: " in l for l in lines)), "oneaxis replay --realtime failed rc=%d" % rc)
    expected = dump_lines(between(lines, "--- expected", "--- candump"))
    capture = dump_lines(after(lines, "--- candump"))
    need(len(expected) > 0 and strip_time(capture) == strip_time(expected), "capture differs from --candump")
    want = stamps(expected)[-1] - stamps(expected)[0]
    bus = stamps(capture)[-1] - stamps(capture)[0]
    ran = float(keyvals([l for l in lines if l.startswith("end ")])["uptime"]) - float(
        keyvals([l for l in lines if l.startswith("start ")])["uptime"])
    # clock_nanosleep(TIMER_ABSTIME) never wakes early, so the process cannot finish before
    # the log's span has passed (/proc/uptime has 10 ms steps). A lower bound, not a timing
    # assert; the bus span (receive times) is printed as the figure.
    need(ran >= want - 0.01, "replay --realtime took %.2f s for a log span of %.3f s" % (ran, want))
    return "%d frames paced: log span %.3f s, bus span %.3f s, process %.2f s" % (len(capture), want, bus, ran)


def run_summary(lines):
    """The "run: [NAME] k=v ..." summary lines, by NAME ("main" for the first, unnamed one)."""
    info = {}
    for l in lines:
        if not l.startswith("run: "):
            continue
        first = l.split()[1]
        key = "main" if "=" in first else first
        info.setdefault(key, {}).update(dict(re.findall(r"(\w+)=(\S*)", l)))
    return info


def check_run_live(lines, rc, oneaxis, dbc, decoder, nmea_check):
    err = between(lines, "--- stderr", "--- nmea")
    need(rc == 0, "oneaxis run failed rc=%d: %s" % (rc, "\n".join(err)))
    s = run_summary(err)
    pulses = int(keyvals([l for l in lines if l.startswith("pulses=")])["pulses"])
    need(s["uart"]["vanished"] == "1" and s["uart"]["reopens"] == "1", "uart: %r" % s["uart"])
    text = "\n".join(err)
    need("uart: /tmp/gps vanished" in text and "uart: /tmp/gps is back" in text, "uart messages missing")
    need(s["pps"]["edges"] == str(pulses) and s["core"]["pps_marks"] == str(pulses),
         "%d PPS pulses, run saw %s, core %s" % (pulses, s["pps"]["edges"], s["core"]["pps_marks"]))
    samples = int(s["main"]["samples"])
    need(samples > 0 and s["core"]["samples"] == str(samples) and s["adc"]["rejected"] == "0",
         "samples: run %d core %s" % (samples, s["core"]["samples"]))
    need(s["adc"]["scale_nv"] == "1220703", "IIO scale %r" % s["adc"]["scale_nv"])
    need(s["led"]["set_failures"] == "0", "LED %r" % s["led"])
    capture = dump_lines(after(lines, "--- candump"))
    need(s["can"]["sent"] == str(len(capture)) and len(capture) > 0 and s["can"]["failures"] == "0",
         "run sent %s frames, candump saw %d" % (s["can"]["sent"], len(capture)))
    can_summary = decode(decoder, dbc, capture)
    serial = [l for l in between(lines, "--- nmea", "--- record") if l.startswith("$")]
    need(serial and serial[0].startswith("$POAXR,READY"), "no ready sentence first: %r" % serial[:1])
    nmea = [l for l in serial if l.startswith("$POAX,")]
    need(len(nmea) > 0 and len(nmea) == len(serial) - 1, "serial output other than one ready and $POAX sentences")
    with tempfile.TemporaryDirectory() as d:
        # The console turned CRLF into LF; the sentences are put back as the core wrote them.
        sent = os.path.join(d, "run.nmea")
        open(sent, "w", newline="").write("".join(l + "\r\n" for l in nmea))
        res = subprocess.run([sys.executable, nmea_check, sent], capture_output=True, text=True)
        need(res.returncode == 0, "serial output: %s %s" % (res.stdout, res.stderr))
        nmea_summary = res.stdout.strip().splitlines()[-1]
        rec = os.path.join(d, "run.rec")
        open(rec, "w").write("\n".join(between(lines, "--- record", "--- candump")) + "\n")
        out = os.path.join(d, "replayed.log")
        res = subprocess.run([oneaxis, "replay", rec, "--quiet", "--json", "--candump", out],
                             capture_output=True, text=True)
        # exit 3: the guest's few seconds have no figures (one line); the record replays all the same
        need(res.returncode == 0 or (res.returncode == 3 and "no figures: " in res.stderr),
             "the record does not replay: %s" % res.stderr)
        js = json.loads(res.stdout)
        replayed = [l for l in open(out).read().splitlines() if l]
    rec_lines = between(lines, "--- record", "--- candump")
    n_records = sum(1 for l in rec_lines if " N " in l)
    # The record holds the PPS edges as P records (oa_record_pps), which the replay feeds to
    # oa_app_isr_pps: it must see every input and make as many frames; how many of them are the
    # same values is reported (all of them, when this was written).
    need(js["samples"] == samples and js["nmea_lines"] == n_records and js["can_frames"] == len(capture),
         "record replay: %d samples, %d NMEA lines, %d frames; live: %d samples, %d lines recorded, %d frames" % (
             js["samples"], js["nmea_lines"], js["can_frames"], samples, n_records, len(capture)))
    same = next((i for i, (a, b) in enumerate(zip(strip_time(replayed), strip_time(capture))) if a != b), len(capture))
    return ("%d samples, %d PPS edges, UART vanished and came back, %d CAN frames (%s), %d sentences (%s); "
            "the --record replays on the host: %d samples, %d NMEA lines, %d frames (identical up to frame %d; "
            "the PPS marks replayed from its P records)") % (
        samples, pulses, len(capture), can_summary, len(nmea), nmea_summary, js["samples"], js["nmea_lines"],
        len(replayed), same)


CHECKS = {
    "can.tools": check_can_tools,
    "can.hal.send": check_can_hal_send,
    "can.hal.errors": check_can_hal_errors,
    "can.hal.downup": check_can_hal_downup,
    "can.hal.absent": check_can_hal_absent,
    "can.hal.appears": check_can_hal_appears,
    "can.hal.enobufs": check_can_hal_enobufs,
    "gpio.pps": check_gpio_pps,
    "gpio.led": check_gpio_led,
    "can.encoded": check_can_encoded,
    "replay.can": check_replay_can,
    "replay.realtime": check_replay_realtime,
    "run.live": check_run_live,
}


def main():
    console, name, extra = sys.argv[1], sys.argv[2], sys.argv[3:]
    lines, rc = section(console, name)
    print("vm.%s: %s" % (name, CHECKS[name](lines, rc, *extra)))


if __name__ == "__main__":
    main()

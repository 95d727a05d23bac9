#!/usr/bin/python3
"""Issue 14 item 3: every output has a range a day of driving fits, and OA_Motion (0x300) says
SATURATED wherever $POAX does.

  --case long-drive   oneaxis simulate car-highway for 2 h with a 60 s GPS outage every 1000 s,
                      replay --candump --nmea-out; the capture decoded with the DBC by
                      tests/output/can_decode.py (consistency and DBC ranges) must have no
                      Saturated frame and no $POAX with status bit 3; the distance sigma (0x301)
                      and epochs (0x303) at the end, extrapolated linearly to 24 h, must stay
                      inside their signals (131 070 m, 131 071). Before the fix DistanceSigma
                      (0.01 m, 655.35 m) saturated after 17 minutes.
  --case sat-agree    a generated log: 5 s of GPS at rest, then a constant +5.7 m/s^2 with no GPS,
                      so the speed passes 999.999 m/s (the $POAX field's end, the CAN speed's is
                      8 388.607): every $POAX whose status has bit 3 must have it in the 0x300
                      frame of the same tick (before the fix: 281 sentences, none on 0x300).
Prints the figures; the last line is "outputs-range: N passed, M failed".
"""
import argparse
import os
import subprocess
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
CAN_DECODE = os.path.join(HERE, "..", "output", "can_decode.py")
DBC = os.path.join(HERE, "..", "..", "docs", "can", "oneaxis.dbc")
DAY_S = 86400
SIGMA_MAX_M = 65535 * 2   # OA_Distance DistanceSigma: 16 bits at 2 m
EPOCHS_MAX = (1 << 17) - 1


def nmea(body):
    c = 0
    for ch in body:
        c ^= ord(ch)
    return "$%s*%02X" % (body, c)


def run(cmd):
    r = subprocess.run(cmd, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
    # exit 3: a replay without figures (the saturating drive's bias never converges): its
    # outputs, which are what is checked here, are written all the same
    no_figures = r.returncode == 3 and cmd[1:2] == ["replay"] and "no figures: " in r.stderr
    if r.returncode != 0 and not no_figures:
        raise RuntimeError("%s: exit %d\n%s%s" % (" ".join(cmd), r.returncode, r.stdout, r.stderr))
    return r.stdout


def frames(path):
    """(id, bytes) of every frame of a candump -L capture, in order."""
    out = []
    with open(path) as f:
        for line in f:
            ident, data = line.split()[2].split("#")
            out.append((int(ident, 16), bytes.fromhex(data)))
    return out


def poax_status(path):
    out = []
    with open(path) as f:
        for line in f:
            if line.startswith("$POAX,"):
                out.append(int(line.split("*")[0].split(",")[6], 16))
    return out


def bits(data, start, size):
    return (int.from_bytes(data, "little") >> start) & ((1 << size) - 1)


def case_long_drive(args):
    work = os.path.join(args.work, "long-drive")
    os.makedirs(work, exist_ok=True)
    log = os.path.join(work, "drive.log")
    seconds = 7200
    outages = []
    for k in range(1, 7):
        outages += ["--outage", "%d:%d" % (1000 * k, 1000 * k + 60)]
    run([args.oneaxis, "simulate", "--scenario", "car-highway", "--seconds", str(seconds), "--seed", "1",
         *outages, "-o", log])
    can_log = os.path.join(work, "drive.can")
    sentences = os.path.join(work, "drive.nmea")
    run([args.oneaxis, "replay", log, "--candump", can_log, "--nmea-out", sentences, "--quiet"])
    decoded = run([sys.executable, CAN_DECODE, "--dbc", DBC, can_log]).strip().splitlines()[-1]
    print("  " + decoded)
    fr = frames(can_log)
    saturated = {}
    sigma_raw = epochs = 0
    for ident, data in fr:
        if data[6] & 1:
            saturated[ident] = saturated.get(ident, 0) + 1
        if ident == 0x301:
            sigma_raw = bits(data, 32, 16)
        if ident == 0x303:
            epochs = bits(data, 20, 17)
    status = poax_status(sentences)
    poax_sat = sum(1 for s in status if s & 0x08)
    sigma_m = sigma_raw * 2
    day_sigma_m = sigma_m * DAY_S / seconds
    day_epochs = epochs * DAY_S / seconds
    print("  frames=%d saturated_frames=%s poax=%d poax_saturated=%d" % (
        len(fr), ",".join("%X:%d" % kv for kv in sorted(saturated.items())) or "0", len(status), poax_sat))
    print("  after %d s: distance_sigma=%d m (%.0f m/h) epochs=%d; a day: distance_sigma=%.0f m of %d, epochs=%.0f of %d"
          % (seconds, sigma_m, sigma_m * 3600 / seconds, epochs, day_sigma_m, SIGMA_MAX_M, day_epochs, EPOCHS_MAX))
    ok = True
    if saturated or poax_sat:
        print("  FAIL: a frame or sentence saturated on an ordinary drive")
        ok = False
    if day_sigma_m >= SIGMA_MAX_M or day_epochs >= EPOCHS_MAX:
        print("  FAIL: a day of this drive does not fit the signals")
        ok = False
    if " range_errors=0 " not in decoded or " mismatches=0 " not in decoded:
        print("  FAIL: can_decode.py found problems")
        ok = False
    return ok


def case_sat_agree(args):
    work = os.path.join(args.work, "sat-agree")
    os.makedirs(work, exist_ok=True)
    log = os.path.join(work, "fast.log")
    recs = []
    for i in range(2000):
        # 2048: 0 m/s^2 at rest; 3300: about +5.7 m/s^2 (the log's 12-bit, 5 V, 3.92 m/s^2/V sensor)
        recs.append((i * 100000, "A %d %d" % (i, 2048 if i < 50 else 3300)))
    for s in range(5):
        t = (s + 1) * 1000000 + 50000
        recs.append((t, "N " + nmea("GPGGA,1200%02d.00,2259.80000,N,12013.10000,E,1,08,1.0,40.0,M,17.0,M,," % s)))
        recs.append((t + 1000, "N " + nmea("GPRMC,1200%02d.00,A,2259.80000,N,12013.10000,E,0.0,63.0,170626,,,A" % s)))
    recs.sort(key=lambda r: r[0])
    with open(log, "w") as f:
        f.write("#oneaxis-log 1\n0 M sample_rate_hz 10\n0 M gps_latency_ms 0\n")
        f.write("0 M accel adc_bits=12 vref_v=5 zero_g_v=2.5 asf=3.9200\n")
        for t, r in recs:
            f.write("%d %s\n" % (t, r))
    can_log = os.path.join(work, "fast.can")
    sentences = os.path.join(work, "fast.nmea")
    run([args.oneaxis, "replay", log, "--candump", can_log, "--nmea-out", sentences, "--quiet"])
    status = poax_status(sentences)
    motion = [data[5] for ident, data in frames(can_log) if ident == 0x300]
    poax_sat = [k for k, s in enumerate(status) if s & 0x08]
    missing = [k for k in poax_sat if k >= len(motion) or not motion[k] & 0x08]
    print("  sentences=%d motion_frames=%d poax_saturated=%d (from tick %s) motion_saturated=%d poax_not_on_0x300=%d"
          % (len(status), len(motion), len(poax_sat), poax_sat[0] if poax_sat else "-",
             sum(1 for m in motion if m & 0x08), len(missing)))
    if not poax_sat:
        print("  FAIL: the log did not make $POAX clamp (the test lost its point)")
        return False
    if len(status) != len(motion) or missing:
        print("  FAIL: $POAX says SATURATED where OA_Motion does not")
        return False
    return True


CASES = {"long-drive": case_long_drive, "sat-agree": case_sat_agree}


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--oneaxis", required=True)
    ap.add_argument("--work", required=True)
    ap.add_argument("--case", action="append", choices=sorted(CASES))
    args = ap.parse_args()
    passed = failed = 0
    for name in args.case or sorted(CASES):
        print("case %s" % name)
        try:
            ok = CASES[name](args)
        except RuntimeError as e:
            print("  FAIL: %s" % e)
            ok = False
        print("  %s" % ("ok" if ok else "FAILED"))
        passed += ok
        failed += not ok
    print("outputs-range: %d passed, %d failed" % (passed, failed))
    return 0 if failed == 0 else 1


if __name__ == "__main__":
    sys.exit(main())

#!/usr/bin/python3
"""Generate a simulated drive as a oneaxis log (docs/log-format.md, version 1) for the
QEMU/host comparison: a stand-in for `oneaxis simulate` until it is on this branch.

Records written: M (scenario, seed, sample rate, latency), A <index> <code> at 10 Hz, and
N <sentence> ($GPRMC, $PGRMV at 1 Hz) stamped when its LF arrives, between two samples.
Scenarios: car-level (stop, accelerate, cruise, brake, stop) and car-highway (merge to
30 m/s, lane changes in speed, exit). Deterministic: fixed seed, no wall clock.
"""
import argparse
import math
import random

RATE_HZ = 10
ASF_MPS2_PER_V = 3.92
VREF_V = 5.0
ZERO_G_V = 2.5
BIAS_MPS2 = 0.049  # 0.005 g, the thesis part's order of magnitude
GPS_OFFSET_SAMPLES = 3  # sentences reach the board 0.3 s into the second


def profile(name):
    """[(duration_s, accel_mps2)] segments."""
    if name == "car-level":
        return [(10, 0.0), (12, 1.5), (40, 0.0), (18, -1.0), (20, 0.0)]
    if name == "car-highway":
        return [(5, 0.0), (30, 1.0), (20, 0.0), (8, 0.4), (20, 0.0), (8, -0.4), (15, 0.0), (26, -1.0), (8, 0.0)]
    raise SystemExit("unknown scenario " + name)


def nmea(body):
    cs = 0
    for ch in body:
        cs ^= ord(ch)
    return "$%s*%02X" % (body, cs)


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--scenario", required=True)
    ap.add_argument("--out", required=True)
    ap.add_argument("--seed", type=int, default=2002)
    args = ap.parse_args()
    rng = random.Random(args.seed)
    accel = []
    for duration, a in profile(args.scenario):
        accel += [a] * (duration * RATE_HZ)
    speed = 0.0
    period_us = 1000000 // RATE_HZ
    events = ["#oneaxis-log 1", "# tests/qemu/gen_scenario.py", "0 M scenario " + args.scenario,
              "0 M seed %d" % args.seed, "0 M seconds %d" % (len(accel) // RATE_HZ),
              "0 M sample_rate_hz %d" % RATE_HZ, "0 M gps_latency_ms 2000"]
    for k, a in enumerate(accel):
        volts = ZERO_G_V + (a + BIAS_MPS2) / ASF_MPS2_PER_V + rng.gauss(0.0, 0.002)
        code = max(0, min(4095, int(round(volts / VREF_V * 4096))))
        events.append("%d A %d %d" % (k * period_us, k, code))
        speed += a / RATE_HZ
        if k % RATE_HZ == GPS_OFFSET_SAMPLES:
            sec = k // RATE_HZ
            hh, mm, ss = 12, (sec // 60) % 60, sec % 60
            gps_speed = max(0.0, speed + rng.gauss(0.0, 0.05))
            knots = gps_speed / 0.514444
            t_us = k * period_us + period_us // 2
            events.append("%d N " % t_us + nmea("GPRMC,%02d%02d%02d.00,A,4807.038,N,01131.000,E,%.2f,90.0,141226,,,A"
                                      % (hh, mm, ss, knots)))
            events.append("%d N " % (t_us + 8000) + nmea("PGRMV,%.1f,%.1f,%.1f" % (gps_speed, 0.0, rng.gauss(0.0, 0.05))))
    with open(args.out, "w") as f:
        f.write("\n".join(events) + "\n")


if __name__ == "__main__":
    main()

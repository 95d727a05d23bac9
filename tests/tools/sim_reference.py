#!/usr/bin/python3
"""A simulated log (tools/oneaxis/lib_sim.h) measured another way, for tests/tools/test_lib_sim.c:
every NMEA sentence through pynmea2 (checksum checked), the physics with numpy. Prints
"key value" lines; the C test holds them to their bounds.

usage: sim_reference.py LOG

  nmea_lines, nmea_bad          N records, and those pynmea2 refuses (checksum or syntax)
  pynmea2_catches_bad           1 if pynmea2 refuses the first sentence with one character changed
  gga, rmc, rmv, gga_nofix      sentence counts (GGA quality 0 = no fix)
  rmv_in_outage, fix_in_outage  PGRMV / GGA with a fix received inside an M outage interval
  a_count, a_bad_stamp          A records, and those not at index x 0.1 s with consecutive indices
  epoch_bad_stamp               epochs whose GGA is not at a whole second + latency - 0.05 s, or
                                whose RMC/PGRMV do not follow 8 / 14 ms after it
  utc_bad_step                  consecutive GGA whose UTC does not advance by one second (mod a day)
  dates                         the distinct RMC dates
  dist_int_err_max              |T distance - trapezoid integral of T speed| max (m)
  gps_speed_err_mean, _sd       |PGRMV velocity| - T speed at the fix time (received - latency),
                                moving (> 3 m/s)
  rmc_vs_rmv_max                |RMC knots x 0.514444 - PGRMV horizontal| max (m/s)
  course_err_max                |RMC course - atan2(east, north)| max (deg), moving
  pos_err_sd                    GGA position's distance from the first fix minus the T distance (m)
  accel_slope, accel_mean, accel_sd
                                the decoded A record minus the T bias minus dv/dt (central
                                difference of T speed), regressed on g sin(grade), the grade taken
                                from PGRMV (atan2(up, horizontal)) where the car moves > 5 m/s:
                                slope 1 and mean 0 within the noise, sd the sensor's noise
"""
import math
import sys

import numpy as np
import pynmea2

G = 9.80665


def main():
    path = sys.argv[1]
    A, T, N, outages = [], [], [], []
    meta = {}
    with open(path) as f:
        for line in f:
            if line.startswith("#"):
                continue
            t, typ, rest = (line.rstrip("\n").split(" ", 2) + [""])[:3]
            t = int(t)
            if typ == "A":
                i, c = rest.split()
                A.append((t, int(i), int(c)))
            elif typ == "T":
                T.append((t, *map(float, rest.split())))
            elif typ == "N":
                N.append((t, rest))
            elif typ == "M":
                k, _, v = rest.partition(" ")
                if k == "outage":
                    a, b = v.split()
                    outages.append((int(a), int(b)))
                else:
                    meta[k] = v
    latency_s = int(meta["gps_latency_ms"]) / 1000.0
    asf = float(meta["accel"].split("asf=")[1])
    out = {}

    # ---- NMEA through pynmea2 ----
    bad, msgs = 0, []
    for t, s in N:
        try:
            msgs.append((t, pynmea2.parse(s, check=True)))
        except pynmea2.ParseError:
            bad += 1
    out["nmea_lines"], out["nmea_bad"] = len(N), bad
    s0 = N[0][1]
    broken = s0[:8] + ("0" if s0[8] != "0" else "1") + s0[9:]
    try:
        pynmea2.parse(broken, check=True)
        out["pynmea2_catches_bad"] = 0
    except pynmea2.ParseError:
        out["pynmea2_catches_bad"] = 1

    def in_outage(t):
        return any(a <= t < b for a, b in outages)

    gga = [(t, m) for t, m in msgs if m.sentence_type == "GGA"]
    rmc = [(t, m) for t, m in msgs if m.sentence_type == "RMC"]
    rmv = [(t, m) for t, m in msgs if getattr(m, "manufacturer", "") == "GRM" and m.data[0] == "V"]
    out["gga"], out["rmc"], out["rmv"] = len(gga), len(rmc), len(rmv)
    out["gga_nofix"] = sum(1 for _, m in gga if m.gps_qual == 0)
    out["rmv_in_outage"] = sum(1 for t, _ in rmv if in_outage(t))
    out["fix_in_outage"] = sum(1 for t, m in gga if m.gps_qual != 0 and in_outage(t))

    # ---- timing ----
    At = np.array([a[0] for a in A])
    Ai = np.array([a[1] for a in A])
    out["a_count"] = len(A)
    out["a_bad_stamp"] = int(np.sum(At != Ai * 100000) + np.sum(np.diff(Ai) != 1))
    by_t = {t: m for t, m in msgs}
    stamps = sorted(by_t)
    bad_epoch = 0
    for t, m in gga:
        frac = (t / 1e6 - (latency_s - 0.05)) % 1.0
        if min(frac, 1.0 - frac) > 1e-6:
            bad_epoch += 1
        nxt = [s for s in stamps if t < s <= t + 20000]
        if [s - t for s in nxt][:1] != [8000]:
            bad_epoch += 1
        if m.gps_qual != 0 and [s - t for s in nxt] != [8000, 14000]:
            bad_epoch += 1
    out["epoch_bad_stamp"] = bad_epoch
    secs = [m.timestamp.hour * 3600 + m.timestamp.minute * 60 + m.timestamp.second for _, m in gga]
    out["utc_bad_step"] = sum(1 for a, b in zip(secs, secs[1:]) if (b - a) % 86400 != 1)
    out["first_utc_s"] = secs[0]
    out["first_gga_s"] = gga[0][0] / 1e6
    out["dates"] = len({m.datestamp for _, m in rmc})
    out["last_date"] = int(rmc[-1][1].data[8])

    # ---- physics ----
    T = np.array(T)
    tt, tv, td, tb = T[:, 0] / 1e6, T[:, 1], T[:, 2], T[:, 3]
    d_int = np.concatenate([[0.0], np.cumsum(0.5 * (tv[1:] + tv[:-1]) * np.diff(tt))])
    out["dist_int_err_max"] = float(np.max(np.abs(d_int - td)))
    out["dist_total"] = float(td[-1])

    fix_t = np.array([t / 1e6 - latency_s + 0.05 for t, _ in rmv])
    ve = np.array([float(m.data[1]) for _, m in rmv])
    vn = np.array([float(m.data[2]) for _, m in rmv])
    vu = np.array([float(m.data[3]) for _, m in rmv])
    ok = (fix_t >= tt[0]) & (np.interp(fix_t, tt, tv) > 3.0)  # moving: at rest |noise| is all there is
    err = np.sqrt(ve ** 2 + vn ** 2 + vu ** 2)[ok] - np.interp(fix_t[ok], tt, tv)
    out["gps_speed_err_mean"], out["gps_speed_err_sd"] = float(err.mean()), float(err.std())
    horiz = np.hypot(ve, vn)
    rmc_fix = {t: m for t, m in rmc if m.status == "A"}
    diffs, course = [], []
    for (t, m), h, e, n in zip(rmv, horiz, ve, vn):
        r = rmc_fix.get(t - 6000)  # the RMC 8 ms after the GGA, the PGRMV 14 ms
        if r is None:
            continue
        diffs.append(abs(float(r.spd_over_grnd) * 0.514444 - h))
        if h > 3.0:
            c = math.degrees(math.atan2(e, n)) % 360.0
            course.append(abs((float(r.true_course) - c + 180.0) % 360.0 - 180.0))
    out["rmc_vs_rmv_max"] = max(diffs)
    out["course_err_max"] = max(course) if course else 0.0
    # position: metres from the first fix (the origin's course is constant) against T distance
    fixes = [(t / 1e6 - latency_s + 0.05, m.latitude, m.longitude) for t, m in gga if m.gps_qual != 0]
    lat0, lon0 = fixes[0][1], fixes[0][2]
    d0 = np.interp(fixes[0][0], tt, td)
    perr = [math.hypot((la - lat0) * 111132.0, (lo - lon0) * 111320.0 * math.cos(math.radians(lat0)))
            - (np.interp(ft, tt, td) - d0) for ft, la, lo in fixes[1:] if np.interp(ft, tt, td) - d0 > 50.0]
    out["pos_err_sd"] = float(np.std(perr)) if perr else 0.0

    codes = np.array([a[2] for a in A], float)
    meas = (codes * 5.0 / 4096.0 - 2.5) * asf
    dvdt = np.gradient(tv, tt)  # central differences inside
    grade = np.interp(tt, fix_t, np.arctan2(vu, np.maximum(horiz, 1e-6)))
    moving = np.interp(tt, fix_t, horiz) > 5.0
    moving[[0, -1]] = False
    x = (G * np.sin(grade))[moving]
    y = (meas - tb - dvdt)[moving]
    if len(x) < 10:  # no moving samples with GPS velocity: nothing to measure (the C test fails it)
        out["accel_slope"] = out["accel_mean"] = out["accel_sd"] = out["grade_range"] = float("nan")
    elif np.ptp(x) > 0.05:
        slope, icpt = np.polyfit(x, y, 1)
        out["accel_slope"] = float(slope)
        out["accel_mean"] = float(np.mean(y - x))
        out["accel_sd"] = float(np.std(y - (slope * x + icpt)))
        out["grade_range"] = float(np.ptp(x))
    else:
        out["accel_slope"] = float("nan")
        out["accel_mean"] = float(np.mean(y))
        out["accel_sd"] = float(np.std(y))
        out["grade_range"] = float(np.ptp(x))
    for k, v in out.items():
        print(k, repr(float(v)))


if __name__ == "__main__":
    main()

#!/usr/bin/python3
"""Issue 9 targets, measured: each case is simulated (or imported from the real comma2k19
minute), replayed through the firmware core with `oneaxis replay --json`, and printed as
    target name=... value=... goal=... met=yes|no [detail]
"ours" is the best of the six thesis strategies with the beyond-the-thesis features switched
on (gyro pitch compensation where the log has G records, else road grade from GPS); the
thesis' own figure is the best of the six without them, from the same run. This test asserts only that every case ran and
printed; with --figures it also writes them as JSON, which beyond.limits holds to the regression limits of
tests/score/limits.json (a target met today must stay met; every figure within today's value plus a margin)."""
import argparse
import os
import sys

from beyond_lib import printed, save_figures, replay, run, sim, target

STRATEGIES = ["window", "open-loop", "limit", "limit-nudge", "limit-relearn", "rls"]


def best(a, path, key, grade, *opts):
    """(value, strategy) minimising key over the six strategies."""
    out = []
    for s in STRATEGIES:
        j = replay(a, path, "--strategy", s, "--grade", grade, *opts)
        if key not in j:
            sys.exit(f"FAIL: replay of {path} with {s} has no '{key}': {j}")
        out.append((j[key], s))
    return min(out)


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--cli", required=True)
    ap.add_argument("--data", required=True)
    ap.add_argument("--work", required=True)
    ap.add_argument("--figures", help="also write the targets as JSON here (the regression limits read it)")
    a = ap.parse_args()
    os.makedirs(a.work, exist_ok=True)
    if a.figures and os.path.exists(a.figures):
        os.remove(a.figures)  # a failed run leaves none: never yesterday's figures

    hw = sim(a, "highway.log", "car-highway", "--gyro")
    v, s = best(a, hw, "v_err_rms_mps", "off", "--gyro")
    target("car_highway_gps_speed_rms", f"{v:.3f}", "<=0.05", v <= 0.05, f"strategy={s} gyro")
    vt, st = best(a, hw, "v_err_rms_mps", "off")
    target("car_highway_gps_speed_rms_thesis", f"{vt:.3f}", "report", True, f"strategy={st} (no gyro)")

    hwo = sim(a, "highway_outage.log", "car-highway", "--gyro", "--outage", "310:370")
    v, s = best(a, hwo, "outage_v_err_max_mps", "off", "--gyro")
    target("car_highway_outage60_speed_max", f"{v:.3f}", "<=0.35", v <= 0.35, f"strategy={s} gyro")
    d, s = best(a, hwo, "outage_pos_err_max_m", "off", "--gyro")
    target("car_highway_outage60_distance_max", f"{d:.2f}", "<=10", d <= 10.0, f"strategy={s} gyro")

    hil = sim(a, "hilly_outage.log", "car-hilly", "--gyro", "--outage", "310:370")
    on, s_on = best(a, hil, "outage_v_err_max_mps", "off", "--gyro")
    held, s_held = best(a, hil, "outage_v_err_max_mps", "auto")
    off, s_off = best(a, hil, "outage_v_err_max_mps", "off")
    target("car_hilly_outage60_speed_max_pitch_comp", f"{on:.3f}", "report", True, f"strategy={s_on} gyro")
    target("car_hilly_outage60_speed_max_grade_held", f"{held:.3f}", "report", True, f"strategy={s_held} grade=auto")
    target("car_hilly_outage60_speed_max_none", f"{off:.3f}", "report", True, f"strategy={s_off}")
    hg, s_hg = best(a, sim(a, "hilly.log", "car-hilly"), "v_err_rms_mps", "auto")
    hn, s_hn = best(a, os.path.join(a.work, "hilly.log"), "v_err_rms_mps", "off")
    target("car_hilly_gps_speed_rms_grade", f"{hg:.3f}", f"<{hn:.3f}(no grade, {s_hn})", hg < hn, f"strategy={s_hg}")

    sp = sim(a, "level_spikes.log", "car-level", "--spikes", "10")
    # the aligner's GPS acceleration limit (issue 14, 15 m/s^2 by default) refuses these 20 m/s
    # spikes before the gate sees them: off in effect here, so the gate's own effect is measured
    off_limit = ["--gps-accel-max", "1000"]
    gated = [replay(a, sp, "--strategy", st, "--gate", "5", *off_limit) for st in STRATEGIES]
    plain = [replay(a, sp, "--strategy", st, *off_limit) for st in STRATEGIES]
    g_best = min((j["v_err_rms_mps"], j["strategy"], j["gate_rejected"]) for j in gated)
    p_best = min((j["v_err_rms_mps"], j["strategy"]) for j in plain)
    target("car_level_spikes_speed_rms_gate", f"{g_best[0]:.3f}", f"<{p_best[0]:.3f}(no gate, {p_best[1]})",
           g_best[0] < p_best[0], f"strategy={g_best[1]} gate_rejected={g_best[2]}")

    rest = sim(a, "level_rest_outage.log", "car-level", "--outage", "6:14")
    z = min((replay(a, rest, "--strategy", st, "--zupt")["outage_v_err_max_mps"], st) for st in STRATEGIES)
    nz = min((replay(a, rest, "--strategy", st)["outage_v_err_max_mps"], st) for st in STRATEGIES)
    target("car_level_rest_outage_speed_max_zupt", f"{z[0]:.3f}", f"<{nz[0]:.3f}(no zupt, {nz[1]})", z[0] < nz[0],
           f"strategy={z[1]}")

    dr = replay(a, hwo, "--gyro", "--dead-reckon")
    target("car_highway_outage60_dr_position_max", f"{dr['outage_dr_pos_err_max_m']:.2f}", "report", True,
           f"sigma_at_max={dr['outage_dr_sigma_at_max_m']:.2f} within_2sigma={dr['outage_dr_within_2sigma']:.3f} "
           f"distance_err_max={dr['outage_pos_err_max_m']:.2f} estimator=default(vehicle filter) gyro")

    lat = replay(a, os.path.join(a.work, "highway.log"), "--latency-est", "use")
    target("latency_est_car_highway", f"{lat['latency_est_s']:.1f}", "2.0(simulated)",
           abs(lat["latency_est_s"] - 2.0) <= 0.15, f"frozen={lat['latency_est_frozen']}")

    lu = replay(a, sim(a, "ultralight.log", "ultralight"), "--latency-est", "use")
    target("latency_est_ultralight", f"{lu['latency_est_s']:.1f}", "2.0(simulated) or not frozen",
           not lu["latency_est_frozen"] or abs(lu["latency_est_s"] - 2.0) <= 0.15,
           f"frozen={lu['latency_est_frozen']} depth_permille={lu['latency_est_depth_permille']} "
           f"pairs={lu['latency_est_pairs']} (a flat curve is not frozen, so not used)")
    ul = sim(a, "ultralight_outage.log", "ultralight", "--gyro", "--outage", "60:90")
    v, s = best(a, ul, "outage_v_err_max_mps", "off", "--gyro")
    target("ultralight_outage30_speed_max", f"{v:.3f}", "<=0.5", v <= 0.5, f"strategy={s} gyro")

    comma = os.path.join(a.work, "comma.log")
    run(a.cli, "import", "comma2k19", os.path.join(a.data, "comma2k19-rav4"), "-o", comma)
    ours, s_ours = best(a, comma, "outage_v_err_max_mps", "off", "--gyro", "--outage", "40.5:100")
    alt, s_alt = best(a, comma, "outage_v_err_max_mps", "alt", "--outage", "40.5:100")
    thesis, s_th = best(a, comma, "outage_v_err_max_mps", "off", "--outage", "40.5:100")
    target("comma2k19_outage20_speed_max_vs_can", f"{ours:.3f}", f"<{thesis:.3f}(best thesis, {s_th})",
           ours < thesis, f"strategy={s_ours} gyro")
    cl = replay(a, comma, "--latency-est", "report")
    target("latency_est_comma2k19", f"{cl['latency_est_s']}", "report", True, f"frozen={cl['latency_est_frozen']}")
    target("comma2k19_outage20_speed_max_grade_held", f"{alt:.3f}", "report", True, f"strategy={s_alt} grade=alt")

    # sigma calibration: car-level and car-hilly (window 3 s, grade, sigma model 0.25 m/s^2)
    cov = [replay(a, p, "--strategy", "window", "--grade", "auto", "--sigma-noise", "0.25")
           for p in (sim(a, "level.log", "car-level"), os.path.join(a.work, "hilly.log"))]
    c1 = [j["sigma1_cover"] for j in cov]
    c2 = [j["sigma2_cover"] for j in cov]
    target("sigma_coverage_1sigma", f"{min(c1):.3f}..{max(c1):.3f}", "0.60..0.75",
           all(0.60 <= c <= 0.75 for c in c1), "runs=car-level,car-hilly")
    target("sigma_coverage_2sigma", f"{min(c2):.3f}", ">=0.93", all(c >= 0.93 for c in c2),
           "runs=car-level,car-hilly")

    profiles(a)
    vehicle_targets(a)
    save_figures(a.figures)
    print(f"targets printed: {len(printed)}")


def truth_bias_span(path, from_s, to_s):
    """The simulated total bias (T records' third value, m/s^2) at from_s and its span over
    [from_s, to_s): what no estimator sees through an outage."""
    vals = []
    with open(path) as f:
        for line in f:
            parts = line.split()
            if len(parts) == 5 and parts[1] == "T":
                t_s = int(parts[0]) / 1e6
                if from_s <= t_s < to_s:
                    vals.append(float(parts[4]))
    return (vals[0], min(vals), max(vals)) if vals else (float("nan"),) * 3


def missed(value, goal, why):
    """The by= and why= of a missed target (value above a <= goal)."""
    return f" by={value - goal:.3f} why=\"{why}\""


def vehicle_targets(a):
    """Issue 13's simulated targets for the default estimator (the vehicle filter), nothing else
    given but the gyro where the target says so. Benchmarks: printed, met or not (the filter is
    tuned on the real drives, docs/estimation.md; these are checks)."""
    hw = sim(a, "v_highway_gyro.log", "car-highway", "--gyro")
    with_gps = replay(a, hw, "--gyro")
    b0, blo, bhi = truth_bias_span(hw, 310.0, 370.0)  # a minute without a tilt step
    wander = (f"the simulator's bias wanders {bhi - blo:.2f} m/s^2 within a minute without a tilt step "
              f"(310-370 s: {blo:.2f}..{bhi:.2f}, T records), which the filter's long-memory bias, tuned on "
              "the real drives' steady sensors, follows late")
    v = with_gps["v_err_rms_mps"]
    target("vehicle_car_highway_gyro_speed_rms", f"{v:.3f}", "<=0.10", v <= 0.10,
           "default estimator, --gyro, GPS throughout" + ("" if v <= 0.10 else missed(v, 0.10, wander)))
    hwo = sim(a, "v_highway_gyro_outage.log", "car-highway", "--gyro", "--outage", "310:370")
    out = replay(a, hwo, "--gyro")
    b0, blo, bhi = truth_bias_span(hwo, 310.0, 370.0)
    v = out["outage_v_err_max_mps"]
    target("vehicle_car_highway_gyro_outage60_speed_max", f"{v:.3f}", "<=1.0", v <= 1.0,
           "default estimator, --gyro, outage 310-370 s" +
           ("" if v <= 1.0 else missed(v, 1.0, f"the simulated bias moves from {b0:.2f} over {blo:.2f}..{bhi:.2f} "
                                              "m/s^2 inside the outage (T records): no GPS, nothing to see it by")))
    nog = replay(a, hwo)
    best_thesis = min((replay(a, hwo, "--strategy", st)["outage_v_err_max_mps"], st) for st in STRATEGIES)
    target("vehicle_car_highway_outage60_speed_max_nogyro", f"{nog['outage_v_err_max_mps']:.3f}",
           f"<={best_thesis[0]:.3f}(best thesis strategy, {best_thesis[1]})",
           nog["outage_v_err_max_mps"] <= best_thesis[0], "default estimator, no gyro")
    demo = replay(a, sim(a, "v_demo.log", "car-highway", "--gyro", "--seed", "1"), "--gyro")
    v = demo["v_err_max_mps"]
    target("vehicle_demo_gyro_speed_err_max", f"{v:.3f}", "<=2.0", v <= 2.0,
           "the demo's drive with its simulated gyro, GPS throughout" +
           ("" if v <= 2.0 else missed(v, 2.0, "see docs/estimation.md")))
    ul = replay(a, sim(a, "v_ultralight_outage.log", "ultralight", "--outage", "60:90"), "--vehicle", "ultralight")
    ulog = sim(a, "v_ultralight_outage.log", "ultralight", "--outage", "60:90")
    b0, blo, bhi = truth_bias_span(ulog, 60.0, 90.0)
    v = ul["outage_v_err_max_mps"]
    target("vehicle_ultralight_outage30_speed_max", f"{v:.3f}", "<=1.0", v <= 1.0,
           "--vehicle ultralight, outage 60-90 s" +
           ("" if v <= 1.0 else missed(v, 1.0, f"the simulated flight's bias spans {blo:.2f}..{bhi:.2f} m/s^2 "
                                              "inside the outage (T records; the thesis' flight drifts 0.008 m/s^3)")))


# Vehicle profiles: one configuration per vehicle class, fixed here, in cmd_tables.c (beyond 9)
# and in docs/estimation.md, not chosen per target. The car's: RLS with a ~33-epoch memory and
# process noise at the part's sample noise (0.085 m/s^2: vibration + white, what a stationary
# recording measures), the sigma model at the same figure, bias jumps detected at 3 sigma
# (the thesis: the bias jumps), gyro pitch with a deadband of 3 sigma
# of the gyro's noise (0.075 deg/s) so a level road does not random-walk the pitch, and epochs
# closed on their PGRMV. The ultralight's: a 40 s window, solved at every epoch, with the bias
# rate (thesis Table 4.4's slope), gyro with the deadband.
CAR_PROFILE = ["--strategy", "rls", "--lambda", "0.97", "--process-noise", "0.085", "--sigma-noise", "0.085",
               "--jump-sigmas", "3", "--gyro", "--gyro-deadband", "0.075", "--close-on-velocity"]
ULTRALIGHT_PROFILE = ["--strategy", "window", "--window", "40", "--window-slide", "--bias-rate", "--gyro",
                      "--gyro-deadband", "0.075"]
SEEDS = range(1, 7)


def over_seeds(a, tag, scen, key, profile, *sim_opts):
    """(max, median, per-seed list) of key over SEEDS."""
    vals = []
    for seed in SEEDS:
        path = sim(a, f"{tag}_{seed}.log", scen, "--seed", str(seed), *sim_opts)
        vals.append(replay(a, path, *profile)[key])
    srt = sorted(vals)
    return max(vals), (srt[len(srt) // 2 - 1] + srt[len(srt) // 2]) / 2.0, vals


def profiles(a):
    """The targets again with the vehicle profiles, over six seeds, on two bias models: the
    simulator's default (a Gauss-Markov wander, sigma 0.10 m/s^2 in 15 s for the car) and the
    thesis' own finding that the bias does not drift by itself but jumps (--bias-wander 0:
    the gear-change and tilt steps, the ultralight's Table 4.4 slope)."""
    for model, opts in (("wander", []), ("steps", ["--bias-wander", "0"])):
        sfx = f"_profile_{model}"
        per = lambda vals, f: ",".join(f % v for v in vals)
        mx, med, vals = over_seeds(a, "p_hw_" + model, "car-highway", "v_err_rms_mps", CAR_PROFILE, "--gyro", *opts)
        target("car_highway_gps_speed_rms" + sfx, f"{mx:.3f}", "<=0.05", mx <= 0.05,
               f"median={med:.3f} seeds={per(vals, '%.3f')} profile=car")
        outage = ["--gyro", "--outage", "310:370", *opts]
        mx, med, vals = over_seeds(a, "p_hwo_" + model, "car-highway", "outage_v_err_max_mps", CAR_PROFILE, *outage)
        target("car_highway_outage60_speed_max" + sfx, f"{mx:.3f}", "<=0.35", mx <= 0.35,
               f"median={med:.3f} seeds={per(vals, '%.3f')} profile=car")
        mx, med, vals = over_seeds(a, "p_hwo_" + model, "car-highway", "outage_pos_err_max_m", CAR_PROFILE, *outage)
        target("car_highway_outage60_distance_max" + sfx, f"{mx:.2f}", "<=10", mx <= 10.0,
               f"median={med:.2f} seeds={per(vals, '%.1f')} profile=car")
        mx, med, vals = over_seeds(a, "p_hil_" + model, "car-hilly", "outage_v_err_max_mps", CAR_PROFILE, *outage)
        target("car_hilly_outage60_speed_max_pitch_comp" + sfx, f"{mx:.3f}", "report", True,
               f"median={med:.3f} seeds={per(vals, '%.3f')} profile=car")
        c1, c2, d1, d2 = [], [], [], []
        for scen in ("car-highway", "car-level", "car-hilly"):
            s1, s2 = [], []
            for seed in SEEDS:
                path = sim(a, f"p_cov_{model}_{scen}_{seed}.log", scen, "--seed", str(seed), "--gyro", *opts)
                j = replay(a, path, *CAR_PROFILE)
                s1.append(j["sigma1_cover"])
                s2.append(j["sigma2_cover"])
            c1 += s1
            c2 += s2
            d1.append(f"{scen}:{min(s1):.3f}..{max(s1):.3f}")
            d2.append(f"{scen}:{min(s2):.3f}")
        target("sigma_coverage_1sigma" + sfx, f"{min(c1):.3f}..{max(c1):.3f}", "0.60..0.75",
               all(0.60 <= c <= 0.75 for c in c1), " ".join(d1) + " (6 seeds each) profile=car")
        target("sigma_coverage_2sigma" + sfx, f"{min(c2):.3f}", ">=0.93", all(c >= 0.93 for c in c2),
               " ".join(d2) + " (6 seeds each) profile=car")
        mx, med, vals = over_seeds(a, "p_ul_" + model, "ultralight", "outage_v_err_max_mps", ULTRALIGHT_PROFILE,
                                   "--gyro", "--outage", "60:90", *opts)
        target("ultralight_outage30_speed_max" + sfx, f"{mx:.3f}", "<=0.5", mx <= 0.5,
               f"median={med:.3f} seeds={per(vals, '%.3f')} profile=ultralight")
        mx, med, vals = over_seeds(a, "p_hwo_" + model, "car-highway", "outage_dr_pos_err_max_m",
                                   CAR_PROFILE + ["--dead-reckon"], *outage)
        target("car_highway_outage60_dr_position_max" + sfx, f"{mx:.2f}", "report", True,
               f"median={med:.2f} seeds={per(vals, '%.1f')} profile=car (the core's $INGGA position)")
    comma = os.path.join(a.work, "comma.log")
    c = replay(a, comma, *CAR_PROFILE, "--outage", "40.5:100")
    target("comma2k19_outage20_speed_max_vs_can_profile", f"{c['outage_v_err_max_mps']:.3f}", "report", True,
           "profile=car")
    for name, opts in (("window_gyro", ["--strategy", "window", "--gyro"]), ("profile", CAR_PROFILE)):
        d = replay(a, comma, *opts, "--dead-reckon", "--outage", "40.5:100")
        target(f"comma2k19_outage20_dr_position_max_vs_gps_{name}", f"{d['outage_dr_vs_gps_err_max_m']:.2f}",
               "report", True, f"fixes={d['outage_dr_vs_gps_fixes']} sigma_at_max={d['outage_dr_vs_gps_sigma_at_max_m']:.2f} "
               f"within_2sigma={d['outage_dr_vs_gps_within_2sigma']:.3f} (the u-blox positions the outage withheld)")


if __name__ == "__main__":
    main()

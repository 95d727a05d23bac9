#!/usr/bin/python3
"""Issue 9 item 5, measured: the accelerometer scale factor estimated jointly with the bias
(oneaxis replay --asf-est). Simulated drives with a part whose true Asf is 3.72 / 3.92 /
4.12 m/s^2 per volt (the core assumes the factory 3.92), and the real comma2k19 minute (the
importer writes the phone's m/s^2 at 3.92, so its true Asf is 3.92 up to the phone's own
calibration), each printed as
    target name=... value=... goal=... met=yes|no [detail]
with the velocity error of the thesis strategies with the nominal 3.92 beside the same run
with the estimate used, and on comma2k19 the Table 4.1 sweep (assumed Asf 3.60..4.10,
velocity error vs the car's CAN speed). The test asserts only that every case ran and
printed; with --figures it writes them as JSON for the regression limits (beyond.limits,
tests/score/limits.json)."""
import argparse
import os
import sys

from beyond_lib import printed, save_figures, replay, run, target

SWEEP = ["3.60", "3.65", "3.70", "3.75", "3.80", "3.85", "3.88", "3.90", "3.92", "3.94", "4.00", "4.05", "4.10"]


def need(j, key, path):
    if key not in j:
        sys.exit(f"FAIL: replay of {path} has no '{key}': {j}")
    return j[key]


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

    # simulated: the estimate against the part's true Asf, and what using it changes
    for scen, strategies in (("car-highway", ("window", "limit-relearn")), ("car-level", ("window", "open-loop"))):
        short = scen.replace("-", "_")
        for asf_true in ("3.72", "3.92", "4.12"):
            path = os.path.join(a.work, f"{short}_asf{asf_true}.log")
            run(a.cli, "simulate", "--scenario", scen, "--asf-true", asf_true, "-o", path)
            rep = replay(a, path, "--asf-est", "report")
            est = need(rep, "asf_est", path)
            sigma = need(rep, "asf_est_sigma", path)
            counts = (f"from_s={need(rep, 'asf_est_from_s', path)} updates={need(rep, 'asf_est_updates', path)} "
                      f"low_excitation={need(rep, 'asf_est_low_excitation', path)} "
                      f"bias_jumps={need(rep, 'asf_est_bias_jumps', path)}")
            if est is None:
                target(f"asf_est_{short}_true{asf_true}", "null", f"{asf_true}(simulated)", False,
                       f"not reportable k={rep['asf_est_k']} {counts}")
            else:
                within = abs(est - float(asf_true)) <= 2.0 * sigma
                target(f"asf_est_{short}_true{asf_true}", f"{est:.3f}", f"{asf_true}(simulated)", within,
                       f"sigma={sigma:.3f} within_2sigma={'yes' if within else 'no'} {counts}")
            for s in strategies:
                nominal = need(replay(a, path, "--strategy", s), "v_err_rms_mps", path)
                used = need(replay(a, path, "--strategy", s, "--asf-est", "use"), "v_err_rms_mps", path)
                target(f"asf_use_{short}_true{asf_true}_{s.replace('-', '_')}_v_err_rms", f"{used:.3f}",
                       f"<{nominal:.3f}(nominal 3.92)", used < nominal, f"strategy={s}")

    # the real minute: the estimate and the Table 4.1 sweep against the CAN speed
    comma = os.path.join(a.work, "comma.log")
    run(a.cli, "import", "comma2k19", os.path.join(a.data, "comma2k19-rav4"), "-o", comma)
    rep = replay(a, comma, "--asf-est", "report")
    est, sigma = need(rep, "asf_est", comma), need(rep, "asf_est_sigma", comma)
    detail = (f"k={rep['asf_est_k']} from_s={need(rep, 'asf_est_from_s', comma)} updates={rep['asf_est_updates']} "
              f"low_excitation={rep['asf_est_low_excitation']} bias_jumps={rep['asf_est_bias_jumps']}")
    target("asf_est_comma2k19", "null" if est is None else f"{est:.3f}", "report", True,
           detail if est is None else f"sigma={sigma:.3f} {detail}")
    for s in ("open-loop", "window", "rls"):
        errs = []
        for asf in SWEEP:
            errs.append(need(replay(a, comma, "--strategy", s, "--asf", asf), "v_err_rms_mps", comma))
        spread = max(errs) - min(errs)
        best = SWEEP[errs.index(min(errs))]
        target(f"table41_comma2k19_{s.replace('-', '_')}_v_err_spread", f"{spread:.3f}", "report", True,
               f"v_err_rms_vs_can={min(errs):.3f}..{max(errs):.3f} at_3.92={errs[SWEEP.index('3.92')]:.3f} "
               f"best_asf={best} sweep=3.60..4.10")
        used = need(replay(a, comma, "--strategy", s, "--asf-est", "use"), "v_err_rms_mps", comma)
        target(f"asf_use_comma2k19_{s.replace('-', '_')}_v_err_rms", f"{used:.3f}",
               f"<{errs[SWEEP.index('3.92')]:.3f}(nominal 3.92)", used < errs[SWEEP.index('3.92')], f"strategy={s}")
    save_figures(a.figures)
    print(f"targets printed: {len(printed)}")


if __name__ == "__main__":
    main()

#!/usr/bin/python3
"""The figures of merit of tools/oneaxis/lib_fom.h computed another way (numpy, whole arrays at
once) for tests/tools/test_lib_fom.c, which writes a run as CSV and compares its own one-pass
figures with what this prints ("key value" lines).

usage: fom_reference.py DIR   (DIR/samples.csv, epochs.csv, refs.csv, truth.csv, setup.csv)

The definitions, from lib_fom.h:
  start      the first sample with an epoch applied and a bias estimate, at or after eval_from;
             the outage figures from the first sample with an epoch applied (at or after eval_from)
  v_rss      RMS of INS speed at each applied epoch's observation tick minus the GPS speed
             (epochs whose call and observation tick are both at or after the start)
  pos_rss    RMS of INS distance since the first such epoch minus the GPS speed integrated
             (trapezoids) over the epochs
  bias       mean and spread (population) over the samples from the start with a bias
  errors     against truth at the sample's stamp, or the reference speed interpolated linearly
             between its records (within the first and last record); the reference distance is
             the reference speed integrated over the compared samples
  cover      fraction of compared samples with |speed error| <= 1 (2) sigma
  outage     samples inside [from, to): max and RMS of the speed error, max of the distance
             error's growth from the outage's first compared sample
"""
import os
import sys

import numpy as np


def load(path, cols):
    if os.path.getsize(path) == 0:
        return np.zeros((0, cols))
    a = np.loadtxt(path, delimiter=",", ndmin=2)
    return a


def main():
    d = sys.argv[1]
    S = load(os.path.join(d, "samples.csv"), 9)  # t_us tick speed dist sigma bias bias_valid epochs apply_epoch_row
    E = load(os.path.join(d, "epochs.csv"), 3)   # call_index obs_tick gps_speed
    R = load(os.path.join(d, "refs.csv"), 2)     # t_us speed
    T = load(os.path.join(d, "truth.csv"), 3)    # t_us speed dist
    setup = dict(np.loadtxt(os.path.join(d, "setup.csv"), delimiter=",", ndmin=2))
    rate = setup[0.0]
    eval_from = setup[1.0]
    outages = [(setup[10.0 + 2 * k], setup[11.0 + 2 * k]) for k in range(int(setup[2.0]))]

    t, tick, v, dist, sig, bias, bvalid, nep = (S[:, k] for k in range(8))
    n = len(t)
    cand = np.nonzero((nep != 0) & (bvalid != 0) & (t >= eval_from))[0]
    speed_c = np.nonzero((nep != 0) & (t >= eval_from))[0]
    out = {"samples": n, "epochs": len(E)}
    if len(speed_c) == 0:
        out["have_figures"] = 0
        for k, val in out.items():
            print(k, val)
        return
    s0 = cand[0] if len(cand) else n
    ss = speed_c[0]
    out["have_figures"] = int(len(cand) > 0)

    # against GPS
    e_ok = [(int(obs), g) for call, obs, g in E if call >= s0 and obs >= s0 and obs <= call]
    if e_ok:
        obs = np.array([o for o, _ in e_ok])
        g = np.array([x for _, x in e_ok])
        dv = v[obs] - g
        gps_d = np.concatenate([[0.0], np.cumsum(0.5 * (g[1:] + g[:-1]) * np.diff(obs) / rate)])
        dp = (dist[obs] - dist[obs[0]]) - gps_d
        out["v_rss"] = np.sqrt(np.mean(dv ** 2))
        out["pos_rss"] = np.sqrt(np.mean(dp ** 2))
    else:
        out["v_rss"] = out["pos_rss"] = 0.0

    whole = np.arange(n) >= s0
    wb = whole & (bvalid != 0)
    out["bias_mean"] = bias[wb].mean() if wb.any() else 0.0
    out["bias_rms"] = bias[wb].std() if wb.any() else 0.0

    # the reference at each sample, and which samples are compared
    if len(T):
        tr = {int(a): (b, c) for a, b, c in T[::-1]}  # the first truth record of a stamp wins
        comp = np.array([i >= ss and int(t[i]) in tr for i in range(n)])
        ref = np.array([tr[int(t[i])][0] if comp[i] else np.nan for i in range(n)])
        ref_d = np.array([tr[int(t[i])][1] if comp[i] else np.nan for i in range(n)])
    elif len(R) >= 2:
        comp = (np.arange(n) >= ss) & (t >= R[0, 0]) & (t <= R[-1, 0])
        ref = np.where(comp, np.interp(t, R[:, 0], R[:, 1]), np.nan)
        ref_d = np.full(n, np.nan)
        idx = np.nonzero(comp)[0]
        seg = 0.5 * (ref[idx][1:] + ref[idx][:-1]) * np.diff(t[idx]) / 1e6
        ref_d[idx] = np.concatenate([[0.0], np.cumsum(seg)])
    else:
        comp = np.zeros(n, bool)
        ref = ref_d = np.full(n, np.nan)
    cw = comp & whole
    if cw.any():
        err = v[cw] - ref[cw]
        i0 = np.nonzero(cw)[0][0]
        if len(R) and not len(T):
            # the whole-run reference distance integrates from the first whole compared sample
            idx = np.nonzero(cw)[0]
            rd = np.concatenate([[0.0], np.cumsum(0.5 * (ref[idx][1:] + ref[idx][:-1]) * np.diff(t[idx]) / 1e6)])
            perr = (dist[idx] - dist[i0]) - rd
        else:
            perr = (dist[cw] - dist[i0]) - (ref_d[cw] - ref_d[i0])
        out["v_err_rms"] = np.sqrt(np.mean(err ** 2))
        out["v_err_max"] = np.max(np.abs(err))
        out["pos_err_max"] = np.max(np.abs(perr))
        out["sigma1_cover"] = np.mean(np.abs(err) <= sig[cw])
        out["sigma2_cover"] = np.mean(np.abs(err) <= 2 * sig[cw])
    else:
        for k in ("v_err_rms", "v_err_max", "pos_err_max", "sigma1_cover", "sigma2_cover"):
            out[k] = 0.0
    # outages: the distance error's growth from the outage's first compared sample
    ov, og = [], 0.0
    for lo, hi in outages:
        m = comp & (t >= lo) & (t < hi)
        idx = np.nonzero(m)[0]
        if len(idx) == 0:
            continue
        ov.extend(v[idx] - ref[idx])
        dp_all = (dist[idx] - ref_d[idx])  # any common baseline: the growth removes it
        og = max(og, np.max(np.abs(dp_all - dp_all[0])))
    ov = np.array(ov)
    out["have_outage"] = int(len(ov) > 0)
    out["outage_v_err_max"] = np.max(np.abs(ov)) if len(ov) else 0.0
    out["outage_v_err_rms"] = np.sqrt(np.mean(ov ** 2)) if len(ov) else 0.0
    out["outage_pos_err_max"] = og
    for k, val in out.items():
        print(k, repr(float(val)))


if __name__ == "__main__":
    main()

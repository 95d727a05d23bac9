#!/usr/bin/python3
"""Plot replay CSVs (oneaxis replay --csv) like thesis Fig. 4.2/4.3.

usage: plot_replay.py [--title T] [--prefix P] -o DIR [LABEL=]RUN.csv ...

Writes into DIR:
  P-speed.png  GPS speed (markers, at each applied epoch) and INS speed of every run, truth or
               reference speed if the log had it; resets marked with a triangle on the INS line
  P-bias.png   the bias estimate of every run over time (and the simulator's true bias)
  P-error.png  INS speed minus truth/reference per run (only if the log had one)
"""
import argparse
import csv
import math
import os
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def load(path):
    cols = {}
    with open(path, newline="") as f:
        r = csv.DictReader(f)
        for row in r:
            for k, v in row.items():
                cols.setdefault(k, []).append(float(v) if v not in ("", None) else math.nan)
    need = {"t_s", "speed_mps", "bias_mps2", "gps_speed_mps", "resets"}
    if not need <= cols.keys():
        sys.exit(f"plot_replay: {path}: not a replay CSV (columns {sorted(need - cols.keys())} missing)")
    return cols


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("-o", "--out-dir", required=True)
    ap.add_argument("--title", default="")
    ap.add_argument("--prefix", default="replay")
    ap.add_argument("runs", nargs="+", help="[LABEL=]file.csv")
    a = ap.parse_args()
    os.makedirs(a.out_dir, exist_ok=True)
    runs = []
    for spec in a.runs:
        label, _, path = spec.rpartition("=")
        label = label or os.path.splitext(os.path.basename(path))[0]
        if not os.path.exists(path):
            sys.exit(f"plot_replay: {path}: no such file")
        runs.append((label, load(path)))

    first = runs[0][1]
    t = first["t_s"]
    ref_key = None
    if any(not math.isnan(v) for v in first.get("truth_speed_mps", [])):
        ref_key, ref_name = "truth_speed_mps", "truth"
    elif any(not math.isnan(v) for v in first.get("ref_speed_mps", [])):
        ref_key, ref_name = "ref_speed_mps", "reference (CAN)"

    fig, ax = plt.subplots(figsize=(10, 4.5))
    gt = [x for x, g in zip(t, first["gps_speed_mps"]) if not math.isnan(g)]
    gv = [g for g in first["gps_speed_mps"] if not math.isnan(g)]
    ax.plot(gt, gv, ".", ms=3, color="black", label="GPS (at its time of validity)")
    if ref_key:
        ax.plot(t, first[ref_key], color="0.6", lw=1, label=ref_name)
    for label, c in runs:
        line, = ax.plot(c["t_s"], c["speed_mps"], lw=1.2, label=f"INS {label}")
        rt = [c["t_s"][i] for i in range(1, len(c["t_s"])) if c["resets"][i] > c["resets"][i - 1]]
        rv = [c["speed_mps"][i] for i in range(1, len(c["t_s"])) if c["resets"][i] > c["resets"][i - 1]]
        if rt:
            ax.plot(rt, rv, "v", color=line.get_color(), ms=7, label=f"resets {label} ({len(rt)})")
    ax.set_xlabel("time (s)")
    ax.set_ylabel("speed (m/s)")
    ax.set_title(a.title or "speed: GPS vs INS")
    ax.grid(alpha=0.3)
    ax.legend(fontsize=8, ncol=2)
    fig.tight_layout()
    fig.savefig(os.path.join(a.out_dir, f"{a.prefix}-speed.png"), dpi=110)
    plt.close(fig)

    fig, ax = plt.subplots(figsize=(10, 3.5))
    if any(not math.isnan(v) for v in first.get("truth_bias_mps2", [])):
        ax.plot(t, first["truth_bias_mps2"], color="0.6", lw=2, label="true bias")
    for label, c in runs:
        ax.plot(c["t_s"], c["bias_mps2"], lw=1.2, label=label)
    ax.set_xlabel("time (s)")
    ax.set_ylabel("bias (m/s²)")
    ax.set_title((a.title + ": " if a.title else "") + "bias estimate")
    ax.grid(alpha=0.3)
    ax.legend(fontsize=8)
    fig.tight_layout()
    fig.savefig(os.path.join(a.out_dir, f"{a.prefix}-bias.png"), dpi=110)
    plt.close(fig)

    written = [f"{a.prefix}-speed.png", f"{a.prefix}-bias.png"]
    if ref_key:
        fig, ax = plt.subplots(figsize=(10, 3.5))
        for label, c in runs:
            err = [s - r for s, r in zip(c["speed_mps"], c[ref_key])]
            ax.plot(c["t_s"], err, lw=1, label=label)
        ax.axhline(0, color="black", lw=0.5)
        ax.set_xlabel("time (s)")
        ax.set_ylabel(f"INS − {ref_name} (m/s)")
        ax.set_title((a.title + ": " if a.title else "") + f"speed error against {ref_name}")
        ax.grid(alpha=0.3)
        ax.legend(fontsize=8)
        fig.tight_layout()
        fig.savefig(os.path.join(a.out_dir, f"{a.prefix}-error.png"), dpi=110)
        plt.close(fig)
        written.append(f"{a.prefix}-error.png")
    print("plot_replay: wrote " + ", ".join(os.path.join(a.out_dir, w) for w in written))


if __name__ == "__main__":
    main()

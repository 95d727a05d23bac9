#!/usr/bin/python3
"""Plot what `oneaxis score --out DIR` wrote: one PNG per drive, a panel per entry (without and
with the gyro): the reference speed, the GPS speed, the core's speed with GPS throughout, the
core's speed in each natural stretch with GPS withheld (shaded).

usage: plot_score.py -o DIR ENTRY.csv ...   (each ENTRY.csv beside its ENTRY-outages.csv;
                                             ENTRY is the drive's name, "-gyro" for the gyro run)
"""
import argparse
import csv
import math
import os

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402


def load(path):
    cols = {}
    with open(path, newline="") as f:
        for row in csv.DictReader(f):
            for k, v in row.items():
                cols.setdefault(k, []).append(float(v) if v not in ("", None) and k != "set" else
                                              (v if k == "set" else math.nan))
    return cols


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("-o", required=True)
    ap.add_argument("entries", nargs="+")
    a = ap.parse_args()
    drives = {}
    for path in a.entries:
        name = os.path.basename(path)[:-4]
        gyro = name.endswith("-gyro")
        drives.setdefault(name[:-5] if gyro else name, []).append((gyro, path))
    for drive, entries in drives.items():
        entries.sort()
        fig, axes = plt.subplots(len(entries), 1, figsize=(12, 3.6 * len(entries)), sharex=True, squeeze=False)
        for ax, (gyro, path) in zip(axes[:, 0], entries):
            c = load(path)
            o = load(path[:-4] + "-outages.csv")
            for s, f, t in zip(o.get("set", []), o.get("from_s", []), o.get("to_s", [])):
                if s == "natural":
                    ax.axvspan(f, t, color="orange", alpha=0.18, lw=0)
            ax.plot(c["t_s"], c["ref_speed_mps"], color="black", lw=1.0, label="reference")
            ax.plot(c["t_s"], c["gps_speed_mps"], ".", color="tab:green", ms=2.5, label="GPS (time of validity)")
            ax.plot(c["t_s"], c["speed_mps"], color="tab:blue", lw=0.8, alpha=0.7, label="core, GPS throughout")
            ax.plot(c["t_s"], c["outage_speed_mps"], color="tab:red", lw=1.4,
                    label="core, GPS withheld (natural stretches, shaded)")
            ax.set_ylabel("speed, m/s")
            ax.set_title(f"{drive}, {'with its gyro (--gyro)' if gyro else 'without the gyro'}")
            ax.grid(alpha=0.3)
            ax.legend(loc="upper right", fontsize=8)
        axes[-1, 0].set_xlabel("log time, s")
        fig.tight_layout()
        out = os.path.join(a.o, f"{drive}-score.png")
        fig.savefig(out, dpi=110)
        plt.close(fig)
        print(f"wrote {out}")


if __name__ == "__main__":
    main()

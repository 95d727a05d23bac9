#!/usr/bin/python3
"""Golden outputs: every simulated scenario and both real drives replayed through the core with
every strategy (the default vehicle filter, both profiles, the six thesis strategies) and a few
option sets, and the default `oneaxis score --json`; one SHA-256 per output ($POAX / $IN* serial
stream, candump, replay CSV, replay JSON) per case, compared with the committed
tests/golden/outputs.sha256.

Any change to what the core outputs for a valid log fails here (issue 17: "regressions that fail
a test"). A deliberate change updates the checksums in the same commit, with the reason:
    /usr/bin/python3 tests/golden/golden_outputs.py --cli build/host/tools/oneaxis/oneaxis \
        --data ../shared/data --work /tmp/golden --update tests/golden/outputs.sha256

usage: golden_outputs.py --cli ONEAXIS --data DIR --work DIR (--check FILE | --update FILE)
"""
import argparse
import hashlib
import json
import os
import subprocess
import sys

SCENARIOS = ["car-level", "car-tilt", "car-highway", "car-hilly", "ultralight"]
# the default (vehicle car), the other profile, and the six thesis strategies of oa_nav.h
STRATEGIES = [
    ("default", []),
    ("ultralight", ["--vehicle", "ultralight"]),
    ("window", ["--strategy", "window"]),
    ("open-loop", ["--strategy", "open-loop"]),
    ("limit", ["--strategy", "limit"]),
    ("limit-nudge", ["--strategy", "limit-nudge"]),
    ("limit-relearn", ["--strategy", "limit-relearn"]),
    ("rls", ["--strategy", "rls"]),
]
# option sets that reach the gate, ZUPT, the sigma model, the 3-state / sliding LS, the grade
# sources, the latency and scale estimators and dead reckoning
VARIANTS = [
    ("plain", []),
    ("mix", ["--gate", "3", "--zupt", "--sigma-noise", "0.05", "--outage", "40:70", "--grade", "alt",
             "--dead-reckon"]),
    ("est", ["--latency-est", "use", "--asf-est", "use", "--outage", "20:35"]),
]
# the thesis strategies' own options (given to the default they select the thesis' window)
THESIS_VARIANT = ("ls", ["--bias-rate", "--window-slide", "--process-noise", "0.05:0.001", "--jump-sigmas", "4",
                         "--outage", "30:60"])
GYRO_VARIANT = ("gyro", ["--gyro", "--outage", "100:160", "--dead-reckon", "--gate", "4"])


def run(cmd, cwd, stdout=None):
    p = subprocess.run(cmd, cwd=cwd, stdout=stdout if stdout is not None else subprocess.PIPE,
                       stderr=subprocess.PIPE, text=True)
    # exit 3: a replay that ran and wrote its outputs but has no figures (the bias never
    # converged: the ultralight with an outage in 86 s), said in one line; its outputs count
    no_figures = p.returncode == 3 and "replay" in cmd[1:2] and "no figures: " in p.stderr
    if p.returncode != 0 and not no_figures:
        sys.exit(f"golden: {' '.join(cmd)} exited {p.returncode}: {p.stderr.strip()[-400:]}")
    return p.stdout


def sha(path):
    with open(path, "rb") as f:
        return hashlib.sha256(f.read()).hexdigest()[:16]


def replay_case(a, name, log, opts):
    """Replay log with opts in the work dir; the four outputs' checksums."""
    out = run([a.cli, "replay", log, "--json", "--quiet", "--csv", "o.csv", "--nmea-out", "o.nmea",
               "--candump", "o.can", *opts], a.work)
    doc = json.loads(out)
    for k in ("wall_s", "cpu_s"):  # timings, not outputs of the core
        doc.pop(k, None)
    with open(os.path.join(a.work, "o.json"), "w") as f:
        f.write(json.dumps(doc))
    return f"{name} " + " ".join(sha(os.path.join(a.work, "o." + x)) for x in ("nmea", "can", "csv", "json"))


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--cli", required=True)
    ap.add_argument("--data", required=True)
    ap.add_argument("--work", required=True)
    g = ap.add_mutually_exclusive_group(required=True)
    g.add_argument("--check")
    g.add_argument("--update")
    a = ap.parse_args()
    a.cli = os.path.abspath(a.cli)
    a.data = os.path.abspath(a.data)
    os.makedirs(a.work, exist_ok=True)

    lines = []
    for sc in SCENARIOS:
        # relative names: the replay JSON carries the file name
        run([a.cli, "simulate", "--scenario", sc, "-o", f"{sc}.log"], a.work)
        run([a.cli, "simulate", "--scenario", sc, "--gyro", "--spikes", "3", "-o", f"{sc}-gyro.log"], a.work)
        for sname, sopts in STRATEGIES:
            for vname, vopts in VARIANTS + ([THESIS_VARIANT] if "--strategy" in sopts else []):
                lines.append(replay_case(a, f"{sc}/{sname}/{vname}", f"{sc}.log", sopts + vopts))
            lines.append(replay_case(a, f"{sc}/{sname}/{GYRO_VARIANT[0]}", f"{sc}-gyro.log",
                                     sopts + GYRO_VARIANT[1]))

    # the real drives, imported as docs/log-format.md documents
    run([a.cli, "import", "comma2k19", os.path.join(a.data, "comma2k19-rav4"), "-o", "comma2k19.log"], a.work)
    rt = os.path.join(a.data, "rtklib-car")
    run([a.cli, "import", "nmea-csv", "--gnss-csv", f"{rt}/gnss.csv", "--gps-latency-ms", "400", "--date", "080725",
         "--accel", f"{rt}/imu.csv", "--accel-col", "ax_g", "--accel-sign", "-1", "--units", "g",
         "--gyro", f"{rt}/imu.csv", "--gyro-col", "gy_dps", "--gyro-units", "dps",
         "--ref", f"{rt}/gnss.csv", "--ref-col", "vn_mps,ve_mps,vu_mps", "--time-offset", "-18",
         "-o", "rtklib-car.log"], a.work)
    for drive, outage in (("comma2k19", "40:60"), ("rtklib-car", "124:170")):
        for sname, sopts in STRATEGIES:
            lines.append(replay_case(a, f"{drive}/{sname}/plain", f"{drive}.log", sopts))
            lines.append(replay_case(a, f"{drive}/{sname}/gyro", f"{drive}.log",
                                     sopts + ["--gyro", "--outage", outage, "--gate", "3", "--dead-reckon"]))

    # the scorecard (its wall time is the one field that is not an output of the core)
    score = json.loads(run([a.cli, "score", "--json", "--data", a.data], a.work))
    score.pop("wall_s", None)
    lines.append("score/default " + hashlib.sha256(json.dumps(score, sort_keys=True).encode()).hexdigest()[:16])

    text = "\n".join(lines) + "\n"
    if a.update:
        with open(a.update, "w") as f:
            f.write("# case nmea can csv json (sha256, first 16 hex): tests/golden/golden_outputs.py\n" + text)
        print(f"golden: wrote {len(lines)} cases to {a.update}")
        return 0
    with open(a.check) as f:
        want = [l.rstrip("\n") for l in f if not l.startswith("#")]
    got = lines
    bad = 0
    want_by = {l.split()[0]: l for l in want}
    for l in got:
        name = l.split()[0]
        if want_by.get(name) != l:
            bad += 1
            print(f"golden: {name} differs: committed '{want_by.get(name)}', now '{l}'")
    missing = set(want_by) - {l.split()[0] for l in got}
    for name in sorted(missing):
        bad += 1
        print(f"golden: {name} is committed but no longer run")
    same = sum(1 for l in got if want_by.get(l.split()[0]) == l)
    print(f"golden: {same} of {len(want)} committed cases identical, {bad} differ or are missing")
    return 1 if bad else 0


if __name__ == "__main__":
    sys.exit(main())

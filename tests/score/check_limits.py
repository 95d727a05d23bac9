#!/usr/bin/python3
"""The accuracy figures held to regression limits (issue 17 item 5: "accuracy that was reached is
a regression limit: once met, a target fails a test if lost").

The figures come from runs the suite already does, never a run of its own:
  beyond   tests/beyond/targets.py --figures FILE (test beyond.targets): the simulated targets
  asf      tests/beyond/asf.py --figures FILE (test beyond.asf): the scale-factor targets
  score    tests/score/check_score.py json (test score.json) leaves WORK/score.json and
           WORK/score.txt: the real-drive target lines and the scorecard's summaries (per drive
           entry and outage set: worst, median, p90 speed error; worst, median distance error;
           within 2 sigma)
  replay   tests/replay/check_replay.py car_highway checks its own figures with check_value()

The limits live in tests/score/limits.json, one figure a line:
  figure   "<source>:<name>" (a range value "a..b" is two figures, <name>.lo and <name>.hi)
  today    the value when the limit was set (replays are deterministic: the run gives it exactly)
  limit    today plus the margin, the way the figure gets worse
  better   lower | higher | near:<x> (the distance from x is what is limited) | same (no truth:
           any move beyond the margin is a change to look at, either way)
  target   the goal the run prints (report: none), met: whether it was met when the limit was set
  reason   why the limit is where it is

A run fails when a figure is beyond its limit, when a target met at `today` is missed, when a
figure has no limit (a new target: add it with --update) or a limit has no figure (a target
removed: remove its line). A figure better than `today`, or a target newly met, passes and says
"improved: tighten the limit": run with --update, which rewrites today and limit from this run
(reasons kept; a new figure gets the margin rule's reason) and commit the file with the change
that improved it. Loosening a limit is the same command and needs its reason in the commit.

Usage:
  check_limits.py --limits limits.json --source beyond --figures FILE [--update]
  check_limits.py --limits limits.json --source score --score-dir DIR [--update]
  check_limits.py --limits limits.json --self-test    (test limits.self_test: the checker
        given today's figures passes, and fails each planted regression)
"""
import argparse
import json
import math
import os
import re
import subprocess
import sys
import tempfile

TARGET_RE = re.compile(r"^target name=(\S+) value=(\S+) goal=(.*?) met=(yes|no)(?: |$)")
SCORE_SUMMARY_KEYS = (("worst_mps", "lower"), ("median_mps", "lower"), ("p90_mps", "lower"), ("pos_worst_m", "lower"),
                      ("pos_median_m", "lower"), ("within_2sigma", "higher"))


# ---- the figures of a run ----------------------------------------------------------------------

def _split(source, name, value, goal, met, detail=""):
    """One printed target as figures: {figure: (value, better, goal, met)}."""
    out = {}
    m = re.fullmatch(r"(-?[0-9.]+)\.\.(-?[0-9.]+)", value)
    if m:
        # a range against a range goal (sigma coverage 0.60..0.75): the low end should rise to the
        # goal's low end, the high end fall to its high end
        out[f"{source}:{name}.lo"] = (float(m.group(1)), "higher", goal, met)
        out[f"{source}:{name}.hi"] = (float(m.group(2)), "lower", goal, met)
        return out
    try:
        v = float(value)
    except ValueError:
        v = value  # "null": a figure that is not a number (an estimate that never converged)
    out[f"{source}:{name}"] = (v, better_of(name, goal), goal, met)
    return out


def better_of(name, goal):
    """Which way the figure improves, from its name and goal."""
    near = re.fullmatch(r"(-?[0-9.]+)\(simulated\).*", goal)
    if near:
        return f"near:{near.group(1)}"  # an estimate of a simulated truth (latency, Asf)
    if name.startswith("latency_est_") or name.startswith("asf_est_"):
        return "same"  # an estimate on a real drive: no truth to be near
    if goal.startswith(">=") or "within_2sigma" in name or "cover" in name:
        return "higher"
    return "lower"


def beyond_figures(source, path):
    with open(path) as f:
        recs = json.load(f)
    figs = {}
    for r in recs:
        figs.update(_split(source, r["name"], r["value"], r["goal"], r["met"], r.get("detail", "")))
    return figs


def score_figures(score_dir):
    figs = {}
    with open(os.path.join(score_dir, "score.txt")) as f:
        for line in f:
            m = TARGET_RE.match(line)
            if m:
                figs.update(_split("score", m.group(1), m.group(2), m.group(3), m.group(4) == "yes"))
    with open(os.path.join(score_dir, "score.json")) as f:
        j = json.load(f)
    for d in j["drives"]:
        tag = f"{d['name']}_{'gyro' if d['gyro'] else 'nogyro'}"
        for set_name, summ in sorted(d["summary"].items()):
            for key, better in SCORE_SUMMARY_KEYS:
                v = summ.get(key)
                figs[f"score:{tag}_{set_name}_{key}"] = ("null" if v is None else float(v), better, "report", True)
    return figs


# ---- margins and limits ------------------------------------------------------------------------

def margin_rule(figure, better):
    """(margin, reason): the intent a limit documents (replays are deterministic: today's run gives
    today's value exactly, the margin is how much worse is still not a regression)."""
    name = figure.split(":", 1)[1]
    if better.startswith("near:") or better == "same":
        if "asf" in name:
            return 0.01, "an estimate: 0.01 m/s^2/V either way of today is a change"
        return 0.1, "an estimate: 0.1 s (one epoch's tenth) either way of today is a change"
    if better == "higher" or name.endswith(".lo") or name.endswith(".hi"):
        return 0.01, "a fraction of samples: 0.01 below today is a regression"
    if "distance" in name or "position" in name or name.endswith("_m"):
        return None, "a distance: today + 5 % (at least 0.5 m)"
    return None, "a speed error: today + 5 % (at least 0.02 m/s)"


def make_limit(figure, value, better, goal="report", met=True):
    """(limit, reason) for a figure at value: today plus the margin rule's margin, the way the
    figure gets worse; a met goal of the form <=X or >=X caps it (losing the target is failing)."""
    limit, reason = _margin_limit(figure, value, better)
    m = re.fullmatch(r"(<=|>=)(-?[0-9.]+)", goal)
    if met and m and not isinstance(value, str):
        g = float(m.group(2))
        if (m.group(1) == "<=" and better == "lower" and limit > g) or (m.group(1) == ">=" and better == "higher"
                                                                           and limit < g):
            limit, reason = g, reason + "; capped at the goal, met today"
    if goal == "report":
        return limit, "no goal (reported); " + reason
    return limit, ("met today; " if met else "missed today (the limit holds today's level); ") + reason


def _margin_limit(figure, value, better):
    margin, reason = margin_rule(figure, better)
    if isinstance(value, str):
        return value, "not a number today: it must stay " + value
    if margin is None:
        floor = 0.5 if "distance" in reason else 0.02
        margin = max(abs(value) * 0.05, floor)
    if better == "lower":
        return math.ceil((value + margin) * 1000 - 1e-6) / 1000, reason
    if better == "higher":
        return math.floor((value - margin) * 1000 + 1e-6) / 1000, reason
    if better.startswith("near:"):
        dev = abs(value - float(better[5:]))
        return math.ceil((dev + margin) * 1000 - 1e-6) / 1000, reason + " (the limit is on |value - %s|)" % better[5:]
    return round(margin, 3), reason + " (the limit is on |value - today|)"


def judge(entry, value, met):
    """(ok, status) of a figure against its limit line."""
    better, today, limit = entry["better"], entry["today"], entry["limit"]
    if isinstance(today, str) or isinstance(value, str):
        if value != today:
            return False, f"CHANGED: {value} (today {today}): not comparable, update the limit with its reason"
        return True, "ok"
    if entry["met"] and not met:
        return False, "LOST: the target was met and is missed"
    if better == "lower":
        worse, gain = value > limit, value < today
    elif better == "higher":
        worse, gain = value < limit, value > today
    elif better.startswith("near:"):
        c = float(better[5:])
        worse, gain = abs(value - c) > limit, abs(value - c) < abs(today - c)
    else:  # same
        worse, gain = abs(value - today) > limit, False
    if worse:
        return False, "REGRESSED: beyond the limit"
    if met and not entry["met"]:
        return True, "improved: the target is met now, tighten the limit (--update)"
    if gain:
        return True, "improved: tighten the limit (--update)"
    return True, "ok"


def check_value(limits_path, figure, value, met=True):
    """One figure checked and printed (for tests that compute their figure themselves); the
    returned bool is the verdict."""
    lim = load(limits_path)
    entry = lim.get(figure)
    if entry is None:
        print(f"limits: FAIL: {figure} has no line in {limits_path}")
        return False
    ok, status = judge(entry, value, met)
    print(f"limits: {figure} today {entry['today']} now {value} limit {entry['limit']} ({entry['better']}) "
          f"target {entry['target']}: {status}")
    return ok


# ---- the file ----------------------------------------------------------------------------------

def load(path):
    with open(path) as f:
        j = json.load(f)
    return {e["figure"]: e for e in j["figures"]}


HEADER = ("The regression limits of the accuracy figures (tests/score/check_limits.py explains every "
          "field; docs/real-drives.md 'Regression limits'). One figure a line; --update rewrites today and "
          "limit from a run, keeping the reasons.")


def save(path, entries):
    keys = ("figure", "today", "limit", "better", "target", "met", "reason")
    lines = [json.dumps({k: e[k] for k in keys}) for e in sorted(entries.values(), key=lambda e: e["figure"])]
    text = '{"about": %s,\n "figures": [\n  %s\n ]}\n' % (json.dumps(HEADER), ",\n  ".join(lines))
    with open(path + ".tmp", "w") as f:
        f.write(text)
    os.replace(path + ".tmp", path)


def self_test(limits_path):
    """Today's beyond figures rebuilt from the limits file pass; each planted change gets its
    verdict (a figure worse than its limit, a met target lost, a figure gone, a new figure: fail;
    a better figure: pass, 'improved')."""
    lim = load(limits_path)
    recs = {}
    for fig, e in lim.items():
        if not fig.startswith("beyond:"):
            continue
        name = fig.split(":", 1)[1]
        base, _, end = name.rpartition(".")
        if end in ("lo", "hi") and base:
            r = recs.setdefault(base, {"name": base, "value": ["", ""], "goal": e["target"], "met": e["met"]})
            r["value"][0 if end == "lo" else 1] = str(e["today"])
        else:
            recs[name] = {"name": name, "value": str(e["today"]), "goal": e["target"], "met": e["met"]}
    for r in recs.values():
        if isinstance(r["value"], list):
            r["value"] = "..".join(r["value"])
    met_lower = next(n for n, r in sorted(recs.items()) if r["met"] and r["goal"].startswith("<=")
                     and lim["beyond:" + n]["better"] == "lower")
    missed_lower = next(n for n, r in sorted(recs.items()) if not r["met"] and lim["beyond:" + n]["better"] == "lower")
    higher = next(n for n, r in sorted(recs.items()) if lim.get("beyond:" + n, {}).get("better") == "higher")

    def bump(name, factor=None, met=None, to=None):
        out = {k: dict(v) for k, v in recs.items()}
        if factor is not None:
            out[name]["value"] = "%.6f" % (float(out[name]["value"]) * factor)
        if to is not None:
            out[name]["value"] = to
        if met is not None:
            out[name]["met"] = met
        return out

    lim_limit = {n: lim["beyond:" + n]["limit"] for n in (met_lower, missed_lower, higher)}
    cases = [
        ("today's figures", recs, True, None),
        ("%s worse than its limit" % missed_lower, bump(missed_lower, to="%.6f" % (lim_limit[missed_lower] * 1.01 + 0.001)),
         False, "REGRESSED"),
        ("%s met target lost (value within the margin)" % met_lower, bump(met_lower, met=False), False, "LOST"),
        ("%s below its limit" % higher, bump(higher, to="%.6f" % (lim_limit[higher] - 0.005)), False, "REGRESSED"),
        ("%s better" % missed_lower, bump(missed_lower, factor=0.5), True, "improved"),
        ("%s gone" % missed_lower, {k: v for k, v in recs.items() if k != missed_lower}, False, "no longer gives"),
        ("a new figure", dict(recs, new_fig={"name": "new_fig", "value": "1.0", "goal": "report", "met": True}),
         False, "no limit"),
    ]
    ok = True
    with tempfile.TemporaryDirectory(prefix="oa-limits-self-") as tmp:
        for what, figs, want_pass, want_text in cases:
            path = os.path.join(tmp, "figures.json")
            with open(path, "w") as f:
                json.dump(list(figs.values()), f)
            p = subprocess.run([sys.executable, os.path.abspath(__file__), "--limits", limits_path, "--source", "beyond",
                                "--figures", path], capture_output=True, text=True)
            passed = p.returncode == 0
            good = passed == want_pass and (want_text is None or want_text in p.stdout)
            print("limits: self-test: %-70s %s (%s)" % (what, "as expected" if good else "WRONG",
                                                       "passes" if passed else "fails"))
            if not good:
                print(p.stdout[-2000:] + p.stderr[-2000:])
            ok &= good
    if not ok:
        sys.exit("FAIL: the limits checker gave a wrong verdict")
    print("limits: self-test OK")


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--limits", required=True)
    ap.add_argument("--source", choices=["beyond", "asf", "score"])
    ap.add_argument("--self-test", action="store_true")
    ap.add_argument("--figures", help="beyond/asf: the JSON the targets script wrote")
    ap.add_argument("--score-dir", help="score: the folder with score.json and score.txt")
    ap.add_argument("--update", action="store_true", help="rewrite this source's limits from this run")
    a = ap.parse_args()
    if a.self_test:
        return self_test(a.limits)
    if a.source is None:
        ap.error("--source is required")
    if a.source == "score":
        figs = score_figures(a.score_dir)
    else:
        figs = beyond_figures(a.source, a.figures)
    lim = load(a.limits) if os.path.exists(a.limits) else {}
    prefix = a.source + ":"
    if a.update:
        keep = {k: e for k, e in lim.items() if not k.startswith(prefix)}
        for fig, (value, better, goal, met) in figs.items():
            limit, rule = make_limit(fig, value, better, goal, met)
            old = lim.get(fig)
            reason = old["reason"] if old and old.get("reason") else rule
            keep[fig] = {"figure": fig, "today": value, "limit": limit, "better": better, "target": goal,
                         "met": met, "reason": reason}
        save(a.limits, keep)
        print(f"limits: {len(figs)} {a.source} figures written to {a.limits}")
        return
    rows, failures, improved = [], 0, 0
    for fig in sorted(set(figs) | {k for k in lim if k.startswith(prefix)}):
        if fig not in lim:
            rows.append((fig, "-", figs[fig][0], "-", figs[fig][2], "yes" if figs[fig][3] else "no",
                         "FAIL: no limit (a new figure: check_limits.py --update, then commit limits.json)"))
            failures += 1
            continue
        e = lim[fig]
        if fig not in figs:
            rows.append((fig, e["today"], "-", e["limit"], e["target"], "-", "FAIL: the run no longer gives this figure"))
            failures += 1
            continue
        value, _, _, met = figs[fig]
        ok, status = judge(e, value, met)
        failures += not ok
        improved += status.startswith("improved")
        now = str(value)
        lim_s = f"{e['limit']}" + ("" if e["better"] in ("lower", "higher") else f" ({e['better']})")
        met_s = ("yes" if met else "no") + ("" if met == e["met"] else f" (was {'yes' if e['met'] else 'no'})")
        rows.append((fig, f"{e['today']}", now, lim_s, e["target"], met_s, status))
    head = ("figure", "today", "now", "limit", "target", "met")
    w = [max(len(str(r[i])) for r in rows + [head]) for i in range(len(head))]
    print("  ".join(h.ljust(w[i]) for i, h in enumerate(head)) + "  status")
    for r in rows:
        print("  ".join(str(r[i]).ljust(w[i]) for i in range(len(head))) + "  " + r[-1])
    met_n = sum(1 for f in figs.values() if f[3] and f[2] != "report")
    print(f"limits: {len(rows)} {a.source} figures, {met_n} targets met, {improved} improved, {failures} failing")
    if failures:
        sys.exit(f"FAIL: {failures} {a.source} figures beyond their limits (tests/score/limits.json)")


if __name__ == "__main__":
    main()

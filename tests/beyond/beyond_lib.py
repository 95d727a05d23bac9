"""beyond_lib.py - what tests/beyond/targets.py and asf.py share: running the oneaxis CLI
(a failing command ends the test with its stderr), replaying a log to its JSON, simulating a
drive into the work directory, and printing one measured target as
    target name=... value=... goal=... met=yes|no [detail]
(the count of printed targets is what the ctests assert). save_figures() writes every printed
target as JSON for the regression limits (tests/score/check_limits.py, tests/score/limits.json)."""
import json
import os
import subprocess
import sys

printed = []
records = []


def run(*args):
    p = subprocess.run(args, capture_output=True, text=True)
    # exit 3: a replay that ran but has no figures (the 120 s ultralight's bias never converges),
    # said in one line; its counters and outputs are what these checks read
    no_figures = p.returncode == 3 and args[1:2] == ("replay",) and "no figures: " in p.stderr
    if p.returncode != 0 and not no_figures:
        sys.exit(f"FAIL: {' '.join(args)}: exit {p.returncode}\n{p.stderr}")
    return p.stdout


def replay(a, path, *opts):
    return json.loads(run(a.cli, "replay", path, "--json", "--quiet", *opts))


def sim(a, name, scen, *opts):
    path = os.path.join(a.work, name)
    run(a.cli, "simulate", "--scenario", scen, *opts, "-o", path)
    return path


def target(name, value, goal, met, detail=""):
    line = f"target name={name} value={value} goal={goal} met={'yes' if met else 'no'}"
    if detail:
        line += f" {detail}"
    print(line, flush=True)
    printed.append(name)
    records.append({"name": name, "value": value, "goal": goal, "met": bool(met), "detail": detail})


def save_figures(path):
    """Every target printed so far, as a JSON list (name, value, goal, met, detail)."""
    if path:
        with open(path + ".tmp", "w") as f:
            json.dump(records, f, indent=1)
        os.replace(path + ".tmp", path)

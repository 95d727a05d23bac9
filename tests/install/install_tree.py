#!/usr/bin/python3
"""install_tree.py - `cmake --install` into a temporary prefix, then the installed tree used
as a user would (issue 15 item 4).

    install_tree.py --build DIR --source DIR --work DIR --systemd 1|0 --version V [--cmake CMAKE]

Checked:
  files     cmake --install BUILD --prefix WORK/prefix installs exactly bin/oneaxis,
            share/man/man1/oneaxis.1, share/oneaxis/oneaxis.dbc,
            share/oneaxis/examples/oneaxis.default and lib/systemd/system/oneaxis.service
            (install_manifest.txt lists the same);
  binary    the installed oneaxis simulates a drive and replays it: JSON (less wall_s and
            cpu_s), $POAX and candump byte-identical to the build tree's oneaxis on that log;
  man       `man -l` renders the installed page (groff -ww: no warning); it is what
            tools/dist/mkman.sh makes of the installed binary's --help texts now (it cannot
            have drifted); it has a section per command `oneaxis --help` lists, and every
            --option any command's --help names;
  dbc       the installed DBC is docs/can/oneaxis.dbc; canmatrix loads it, and decodes every
            frame of the installed replay's --candump with it (each id is in it);
  unit      Type=notify with WatchdogSec (libsystemd build) or Type=simple without; ExecStart
            the installed binary, EnvironmentFile PREFIX/etc/default/oneaxis;
            `systemd-analyze verify` passes with no message (MANPATH=the installed pages, so
            its man:oneaxis(1) check finds the installed page). Without systemd-analyze on
            the machine this one check is skipped, and says so;
  example   the example's ONEAXIS_ARGS (sourced by sh, as systemd reads it) is accepted by the
            installed `oneaxis run`: with its UART swapped for an absent device, the run stops
            at opening that device, not at an option.
  staged    DESTDIR=WORK/stage --prefix /usr (a package's install): the same files under
            stage/usr, and the unit says /usr/bin/oneaxis and /etc/default/oneaxis.
Prints "install-tree: ..." lines and exits 0, or "install-tree: FAIL ..." and 1.
"""
import argparse
import json
import logging
import os
import re
import shutil
import subprocess
import sys

TIMING_KEYS = ("wall_s", "cpu_s")
EXPECTED = ["bin/oneaxis", "lib/systemd/system/oneaxis.service", "share/man/man1/oneaxis.1",
            "share/oneaxis/examples/oneaxis.conf", "share/oneaxis/examples/oneaxis.default",
            "share/oneaxis/oneaxis.dbc"]


def fail(msg):
    print("install-tree: FAIL " + msg)
    sys.exit(1)


def run(cmd, **kw):
    p = subprocess.run(cmd, stdout=subprocess.PIPE, stderr=subprocess.PIPE, **kw)
    if p.returncode != 0:
        fail("%s: exit %d: %s" % (" ".join(cmd), p.returncode, p.stderr.decode(errors="replace")[-400:]))
    return p


def read(path, mode="r"):
    with open(path, mode) as f:
        return f.read()


def check_files(a, prefix):
    found = sorted(os.path.relpath(os.path.join(d, f), prefix) for d, _, fs in os.walk(prefix) for f in fs)
    if found != EXPECTED:
        fail("installed %s, expected %s" % (found, EXPECTED))
    manifest = sorted(os.path.relpath(l, prefix) for l in read(os.path.join(a.build, "install_manifest.txt")).split())
    if manifest != EXPECTED:
        fail("install_manifest.txt lists %s" % manifest)
    if not os.access(os.path.join(prefix, "bin/oneaxis"), os.X_OK):
        fail("bin/oneaxis is not executable")
    print("install-tree files: %d installed under the prefix: %s" % (len(found), " ".join(found)))


def check_binary(a, prefix, built):
    inst = os.path.join(prefix, "bin/oneaxis")
    log = os.path.join(a.work, "sim.log")
    run([inst, "simulate", "--scenario", "car-highway", "--seconds", "120", "--seed", "3", "-o", log])
    outs = {}
    for tag, exe in (("installed", inst), ("build", built)):
        d = os.path.join(a.work, tag)
        os.makedirs(d, exist_ok=True)
        p = run([exe, "replay", log, "--json", "--quiet", "--nmea-out", os.path.join(d, "out.nmea"),
                 "--candump", os.path.join(d, "out.candump")])
        js = json.loads(p.stdout)
        for k in TIMING_KEYS:  # how long this run took, not what it computed
            js.pop(k, None)
        outs[tag] = (json.dumps(js, sort_keys=True).encode(), read(os.path.join(d, "out.nmea"), "rb"), read(os.path.join(d, "out.candump"), "rb"))
    if outs["installed"] != outs["build"]:
        fail("the installed oneaxis replays %s differently from the build tree's" % log)
    json_b, nmea_b, can_b = outs["installed"]
    if nmea_b.count(b"$POAX,") == 0 or not can_b:
        fail("the installed replay wrote no $POAX or no CAN frame")
    print("install-tree binary: installed simulate + replay of a 120 s car-highway drive: JSON %d B, "
          "%d $POAX, %d CAN frames, identical to the build tree's oneaxis (JSON less its timings)"
          % (len(json_b), nmea_b.count(b"$POAX,"), can_b.count(b"\n")))
    return os.path.join(a.work, "installed", "out.candump")


def check_man(a, prefix):
    inst = os.path.join(prefix, "bin/oneaxis")
    page = os.path.join(prefix, "share/man/man1/oneaxis.1")
    regen = os.path.join(a.work, "regen.1")
    run(["sh", os.path.join(a.source, "tools/dist/mkman.sh"), inst, a.version, regen])
    if read(regen, "rb") != read(page, "rb"):
        fail("the installed man page is not what mkman.sh makes of the installed binary's --help")
    g = run(["groff", "-man", "-Tutf8", "-ww", "-z", page])
    if g.stderr:
        fail("groff warns about the man page: %s" % g.stderr.decode()[:400])
    env = dict(os.environ, MANWIDTH="80", LC_ALL="C.UTF-8")
    env.pop("MAN_KEEP_FORMATTING", None)
    m = run(["man", "-l", page], env=env)
    if m.stderr:
        fail("man -l: %s" % m.stderr.decode()[:400])
    text = m.stdout.decode()
    for head in ("NAME", "SYNOPSIS", "DESCRIPTION", "COMMANDS", "ENVIRONMENT", "FILES"):
        if not re.search(r"^%s$" % head, text, re.M):
            fail("man -l: no %s section" % head)
    main = run([inst, "--help"]).stdout.decode()
    cmds = re.findall(r"^  ([a-z0-9]+) ", main.split("commands:", 1)[1], re.M)
    options = sections = 0
    for c in cmds:
        if c == "version":
            continue
        sections += 1
        if not re.search(r"^   oneaxis %s$" % c, text, re.M):
            fail("man -l: no section for 'oneaxis %s'" % c)
        h = run([inst, c, "--help"]).stdout.decode()
        for opt in sorted(set(re.findall(r"(?<![\w-])--[a-z0-9][a-z0-9-]*", h))):
            if opt not in text:
                fail("man -l: %s of 'oneaxis %s --help' is not on the page" % (opt, c))
            options += 1
    print("install-tree man: man -l renders %d lines, no groff warning, regenerated identical; "
          "a section for each of %d commands, the %d options their --help names all on the page"
          % (text.count("\n"), sections, options))


def check_dbc(a, prefix, candump):
    dbc = os.path.join(prefix, "share/oneaxis/oneaxis.dbc")
    if read(dbc, "rb") != read(os.path.join(a.source, "docs/can/oneaxis.dbc"), "rb"):
        fail("the installed DBC differs from docs/can/oneaxis.dbc")
    logging.getLogger("canmatrix").setLevel(logging.ERROR)
    import can
    import canmatrix
    import canmatrix.formats
    db = canmatrix.formats.loadp_flat(dbc)
    if db is None or len(db.frames) == 0:
        fail("canmatrix loads no frame from %s" % dbc)
    decoded = 0
    with open(candump) as f:
        for msg in can.CanutilsLogReader(f):
            fr = db.frame_by_id(canmatrix.ArbitrationId(msg.arbitration_id, extended=msg.is_extended_id))
            if fr is None:
                fail("CAN id 0x%X of the installed replay is not in the installed DBC" % msg.arbitration_id)
            fr.decode(bytes(msg.data))
            decoded += 1
    print("install-tree dbc: canmatrix loads %d frames (%s); %d frames of the installed replay decoded with it"
          % (len(db.frames), " ".join("0x%X" % f.arbitration_id.id for f in db.frames), decoded))


def check_unit(a, prefix):
    unit = os.path.join(prefix, "lib/systemd/system/oneaxis.service")
    text = read(unit)
    want_type = "notify" if a.systemd else "simple"
    if not re.search(r"^Type=%s$" % want_type, text, re.M):
        fail("the unit is not Type=%s (libsystemd build: %d)" % (want_type, a.systemd))
    if bool(re.search(r"^WatchdogSec=", text, re.M)) != bool(a.systemd):
        fail("WatchdogSec= %s in a build %s libsystemd" % ("set" if not a.systemd else "missing",
                                                          "without" if not a.systemd else "with"))
    exe = "ExecStart=%s run $ONEAXIS_ARGS" % os.path.join(prefix, "bin/oneaxis")
    if not re.search(r"^%s$" % re.escape(exe), text, re.M):
        fail("the unit's ExecStart is not '%s'" % exe)
    env = "EnvironmentFile=%s" % os.path.join(prefix, "etc/default/oneaxis")
    if not re.search(r"^%s$" % re.escape(env), text, re.M):
        fail("the unit's EnvironmentFile is not '%s'" % env)
    sa = shutil.which("systemd-analyze")
    if sa is None:
        print("install-tree unit: Type=%s, ExecStart and EnvironmentFile under the prefix; "
              "systemd-analyze is not on this machine: verify skipped" % want_type)
        return
    p = subprocess.run([sa, "verify", unit], stdout=subprocess.PIPE, stderr=subprocess.STDOUT,
                       env=dict(os.environ, MANPATH=os.path.join(prefix, "share/man")))
    if p.returncode != 0 or p.stdout.strip():
        fail("systemd-analyze verify %s: exit %d: %s" % (unit, p.returncode, p.stdout.decode()[:600]))
    print("install-tree unit: Type=%s%s, ExecStart and EnvironmentFile under the prefix; "
          "systemd-analyze verify: no message" % (want_type, " + WatchdogSec" if a.systemd else ""))


def check_example(a, prefix):
    ex = os.path.join(prefix, "share/oneaxis/examples/oneaxis.default")
    args = run(["sh", "-c", '. "$1" && printf "%s" "$ONEAXIS_ARGS"', "sh", ex]).stdout.decode().split()
    if "--uart" not in args or "--adc" not in args:
        fail("the example's ONEAXIS_ARGS has no --uart or --adc: %r" % args)
    absent = os.path.join(a.work, "no-such-tty")
    i = args.index("--uart")
    args[i + 1] = absent
    p = subprocess.run([os.path.join(prefix, "bin/oneaxis"), "run"] + args, stdout=subprocess.PIPE,
                       stderr=subprocess.PIPE, timeout=30, cwd=a.work)
    err = p.stderr.decode()
    if p.returncode == 0 or ("uart: cannot open %s" % absent) not in err:
        fail("oneaxis run with the example's ONEAXIS_ARGS: exit %d: %s" % (p.returncode, err[:400]))
    print("install-tree example: %d arguments of ONEAXIS_ARGS accepted by the installed oneaxis run "
          "(it stops at opening the UART: %s)" % (len(args), err.strip().splitlines()[0]))
    # the example configuration file: every key taken by the installed binary, shown as in force
    conf = os.path.join(prefix, "share/oneaxis/examples/oneaxis.conf")
    p = subprocess.run([os.path.join(prefix, "bin/oneaxis"), "run", "--config", conf, "--print-config"],
                       stdout=subprocess.PIPE, stderr=subprocess.PIPE, timeout=30, cwd=a.work)
    keys = [l.split("=")[0].strip() for l in open(conf) if "=" in l and not l.lstrip().startswith("#")]
    shown = [l for l in p.stdout.decode().splitlines() if ("# file %s:" % conf) in l]
    if p.returncode != 0 or len(shown) != len(keys) or not keys:
        fail("oneaxis run --config %s --print-config: exit %d, %d of %d keys from the file: %s" % (
            conf, p.returncode, len(shown), len(keys), p.stderr.decode()[:400]))
    print("install-tree example config: %d keys read by the installed oneaxis run --config" % len(keys))


def check_staged(a):
    """A package's install: DESTDIR=STAGE --prefix /usr. The files land under STAGE/usr and the
    unit names the paths of the installed system: /usr/bin/oneaxis, /etc/default/oneaxis."""
    stage = os.path.join(a.work, "stage")
    run([a.cmake, "--install", a.build, "--prefix", "/usr"], env=dict(os.environ, DESTDIR=stage))
    found = sorted(os.path.relpath(os.path.join(d, f), stage) for d, _, fs in os.walk(stage) for f in fs)
    want = ["usr/" + f for f in EXPECTED]
    if found != want:
        fail("DESTDIR=%s --prefix /usr installed %s" % (stage, found))
    text = read(os.path.join(stage, "usr/lib/systemd/system/oneaxis.service"))
    for line in ("ExecStart=/usr/bin/oneaxis run $ONEAXIS_ARGS", "EnvironmentFile=/etc/default/oneaxis"):
        if not re.search(r"^%s$" % re.escape(line), text, re.M):
            fail("DESTDIR=STAGE --prefix /usr: the unit has no '%s'" % line)
    print("install-tree staged: DESTDIR=STAGE --prefix /usr: %d files under STAGE/usr, the unit runs "
          "/usr/bin/oneaxis with /etc/default/oneaxis" % len(found))


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--build", required=True)
    ap.add_argument("--source", required=True)
    ap.add_argument("--work", required=True)
    ap.add_argument("--systemd", type=int, required=True)
    ap.add_argument("--version", required=True)
    ap.add_argument("--cmake", default="cmake")
    a = ap.parse_args()
    shutil.rmtree(a.work, ignore_errors=True)
    prefix = os.path.join(a.work, "prefix")
    os.makedirs(a.work)
    run([a.cmake, "--install", a.build, "--prefix", prefix])
    check_files(a, prefix)
    candump = check_binary(a, prefix, os.path.join(a.build, "tools/oneaxis/oneaxis"))
    check_man(a, prefix)
    check_dbc(a, prefix, candump)
    check_unit(a, prefix)
    check_example(a, prefix)
    check_staged(a)
    print("install-tree: installed tree OK")
    return 0


if __name__ == "__main__":
    sys.exit(main())

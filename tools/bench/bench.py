#!/usr/bin/python3
"""oneaxis bench: every speed and memory figure of docs/performance.md, each with how it
was measured. Run through `oneaxis bench [--json] [--quick]` (tools/oneaxis/cmd_bench.c).

  1. Cortex-M3 cost   oneaxis-bench.elf (tools/bench/stm32) on QEMU netduino2 with
                      -icount shift=0: TIM5 counts executed instructions around each section
                      of a simulated car-highway drive (1 h; --quick: 60 s)
  2. Footprint        the production image (hal/stm32f2/tools/footprint.py), the core alone
                      (arm-none-eabi-size, the M3 image's map, sizeof the app handle for M3
                      and M0), worst-case stack (-fstack-usage call graphs) and the painted
                      stack's high-water mark after a QEMU run of oneaxis-hil.elf
  3. Host throughput  `oneaxis replay` of the simulated hour on the host-release preset,
                      median of 5 wall-clock runs, and callgrind's instruction count
  4. NMEA vs gpsd     our line reader + parsers and gpsdecode on the same bytes
  5. Fixed vs double  tests/bench/fixed_vs_double.cpp (the tests/reference double code) and
                      reference_deviation's accuracy lines

Full mode builds what it needs (cortex-m3, cortex-m0, host-release, and a Release tree with
the test programs in build/bench-release). --quick uses the oneaxis binary that called it
and its own build tree for the host figures, a 60 s drive and single runs: the figures
are all printed, with the method saying so, in well under a minute.
No figure is compared to a limit here except to print whether a target was met.
"""
import argparse
import json
import os
import platform
import re
import resource
import shlex
import shutil
import statistics
import subprocess
import sys
import time

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, HERE)
import feed as feedmod  # noqa: E402

CYCLES_PER_INSTRUCTION = 1.25  # assumed for the real Cortex-M3 (flash wait states, branches)
QEMU_TIMEOUT_S = 600


class BenchError(Exception):
    pass


def run(cmd, cwd=None, log=None, stdin=None, timeout=None, env=None):
    """Run a command; on failure show its output and stop the bench."""
    r = subprocess.run(cmd, cwd=cwd, stdin=stdin, capture_output=True, text=True, timeout=timeout, env=env)
    if log:
        with open(log, "w") as f:
            f.write(r.stdout)
            f.write(r.stderr)
    if r.returncode != 0:
        raise BenchError("%s failed (exit %d):\n%s%s" % (" ".join(cmd), r.returncode, r.stdout[-3000:], r.stderr[-3000:]))
    return r


class Figures:
    """The table: ordered rows of (key, section, label, value, unit, target, met, method)."""

    def __init__(self):
        self.rows = []

    def add(self, key, section, label, value, unit, method, target=None, met=None):
        self.rows.append({"key": key, "section": section, "label": label, "value": value, "unit": unit,
                          "target": target, "met": met, "method": method})

    def as_dict(self):
        return {r["key"]: r for r in self.rows}


def timed(cmd, stdin=None):
    """Run cmd; return (wall s, CPU s of the child: user + sys, CompletedProcess). On a machine
    shared with other jobs the CPU time is the steadier figure; both are printed."""
    before = resource.getrusage(resource.RUSAGE_CHILDREN)
    t0 = time.perf_counter()
    r = subprocess.run(cmd, stdin=stdin, stdout=subprocess.PIPE, stderr=subprocess.PIPE)
    wall = time.perf_counter() - t0
    after = resource.getrusage(resource.RUSAGE_CHILDREN)
    if r.returncode != 0:
        raise BenchError("%s failed (exit %d): %s" % (" ".join(cmd), r.returncode,
                                                      r.stderr.decode(errors="replace")[-1000:]))
    cpu = (after.ru_utime - before.ru_utime) + (after.ru_stime - before.ru_stime)
    return wall, cpu, r


# ---------------------------------------------------------------- builds

def build_trees(args, work):
    src = args.source
    logs = {}
    for preset in ("cortex-m3", "cortex-m0"):
        log = os.path.join(work, "build-%s.log" % preset)
        run(["cmake", "--workflow", "--preset", preset], cwd=src, log=log)
        logs[preset] = log
    if args.quick:
        tree = os.path.normpath(os.path.join(os.path.dirname(args.oneaxis), "..", ".."))
        run(["cmake", "--build", tree, "-j2", "--target", "bench_fixed_double", "reference_deviation"],
            log=os.path.join(work, "build-host-tests.log"))
        return {"oneaxis": args.oneaxis, "tree": tree, "host_build": "the calling build (%s)" % tree}
    run(["cmake", "--preset", "host-release"], cwd=src, log=os.path.join(work, "build-host-release.log"))
    run(["cmake", "--build", "--preset", "host-release", "-j2", "--target", "oneaxis"], cwd=src,
        log=os.path.join(work, "build-host-release.log"))
    rel = os.path.join(src, "build", "bench-release")
    run(["cmake", "-S", src, "-B", rel, "-DCMAKE_BUILD_TYPE=Release", "-DONEAXIS_TARGET=host", "-DONEAXIS_TESTS=ON"],
        log=os.path.join(work, "build-bench-release.log"))
    run(["cmake", "--build", rel, "-j2", "--target", "bench_fixed_double", "reference_deviation"],
        log=os.path.join(work, "build-bench-release.log"))
    return {"oneaxis": os.path.join(src, "build", "host-release", "tools", "oneaxis", "oneaxis"), "tree": rel,
            "host_build": "host-release preset (-O3); test programs from build/bench-release (Release)"}


# ---------------------------------------------------------------- 1. Cortex-M3 cost

def qemu_cmd(elf):
    return ["timeout", str(QEMU_TIMEOUT_S), "qemu-system-arm", "-M", "netduino2", "-nographic", "-monitor", "none",
            "-icount", "shift=0,sleep=off", "-semihosting-config", "enable=on,target=native", "-kernel", elf]


def m3_cost(args, host, work, fig, seconds):
    src = args.source
    elf = os.path.join(src, "build", "cortex-m3", "tools", "bench", "stm32", "oneaxis-bench.elf")
    log = os.path.join(work, "drive.log")
    run([host["oneaxis"], "simulate", "--scenario", "car-highway", "--seconds", str(seconds), "-o", log])
    feedmod.convert(log, os.path.join(work, "bench.feed"))
    t0 = time.perf_counter()
    r = run(qemu_cmd(elf), cwd=work, timeout=QEMU_TIMEOUT_S + 10)
    wall = time.perf_counter() - t0
    text = r.stdout + r.stderr  # QEMU writes semihosting SYS_WRITE0 to stderr when it is not a tty
    with open(os.path.join(work, "bench.qemu.out"), "w") as f:
        f.write(text)
    head, end, samples, epochs = None, None, [], []
    for line in text.splitlines():
        if "#BENCH" in line:
            head = dict(kv.split("=") for kv in line[line.index("#BENCH"):].split()[1:])
        elif line.startswith("#END"):
            end = dict(kv.split("=") for kv in line.split()[1:])
        elif line.startswith("S "):
            p = line.split()
            samples.append((int(p[1]), int(p[2]), int(p[3]), int(p[4]), int(p[5]) if len(p) > 5 else 0))
        elif line.startswith("E "):
            p = line.split()
            parses = [tuple(x.split("=")) for x in p[7:]]
            epochs.append({"tick": int(p[1]), "lines": int(p[2]), "app": int(p[3]), "line": int(p[4]),
                           "align": int(p[5]), "est": int(p[6]), "parse": [(t, int(c)) for t, c in parses]})
    if head is None or end is None or not samples or not epochs:
        raise BenchError("oneaxis-bench.elf printed no complete run (see %s/bench.qemu.out)" % work)
    if int(end["mismatches"]) != 0:
        raise BenchError("oneaxis-bench.elf: the timed split differs from oa_app at %s samples" % end["mismatches"])
    how = ("oneaxis-bench.elf on qemu-system-arm -M netduino2 -icount shift=0: TIM5 read before/after, "
           "minus an empty section (%s); car-highway %d s (%d samples, %d epochs)" %
           (head["calib"], seconds, len(samples), len(epochs)))
    step = [s[1] for s in samples]
    nav = [s[2] for s in samples]
    out = [s[3] for s in samples]
    fig.add("m3.sample_step.median", "Cortex-M3 cost", "sample step (oa_app_poll, one sample), median",
            statistics.median(step), "instr", how, "<= 1500", statistics.median(step) <= 1500)
    fig.add("m3.sample_step.max", "Cortex-M3 cost", "sample step, worst case over the drive", max(step), "instr", how,
            "<= 2500", max(step) <= 2500)
    fig.add("m3.sample_nav.median", "Cortex-M3 cost", "  of which sampler + navigation, median", statistics.median(nav),
            "instr", how)
    fig.add("m3.sample_outputs.median", "Cortex-M3 cost", "  of which output packing ($POAX + CAN), median",
            statistics.median(out), "instr", how)
    fig.add("m3.sample_outputs.max", "Cortex-M3 cost", "  output packing, max (1 Hz CAN frames)", max(out), "instr", how)
    # the $POAX share: the timer is read once more between the sentence and the CAN frames
    poax = [s[4] for s in samples if s[4] > 0]
    can = [s[3] - s[4] for s in samples if s[4] > 0]
    if poax:
        how_split = how + "; the timer also read between oa_sentence_encode and the first oa_can_pack_*"
        fig.add("m3.sample_poax.median", "Cortex-M3 cost", "    $POAX (oa_sentence_encode), median",
                statistics.median(poax), "instr", how_split)
        fig.add("m3.sample_can.median", "Cortex-M3 cost", "    CAN frames, median (10 Hz: OA_Motion + OA_Distance)",
                statistics.median(can), "instr", how_split)
        fig.add("m3.sample_can.max", "Cortex-M3 cost", "    CAN frames, max (1 Hz: + Estimator, Aiding, Diag)",
                max(can), "instr", how_split)
    three = [e for e in epochs if e["lines"] == 3]
    ep = three if three else epochs
    app = [e["app"] for e in ep]
    fig.add("m3.epoch.median", "Cortex-M3 cost", "GPS epoch, 3 sentences (oa_app_poll), median",
            statistics.median(app), "instr", how, "<= 10000", statistics.median(app) <= 10000)
    fig.add("m3.epoch.max", "Cortex-M3 cost", "GPS epoch, worst case over the drive", max(app), "instr", how,
            "<= 25000", max(app) <= 25000)
    fig.add("m3.epoch_line.median", "Cortex-M3 cost", "  line assembly (oa_line_feed_bytes, all bytes), median",
            statistics.median(e["line"] for e in ep), "instr", how)
    types = {}
    for e in ep:
        for t, c in e["parse"]:
            types.setdefault(t, []).append(c)
    for t in sorted(types):
        fig.add("m3.parse.%s.median" % t, "Cortex-M3 cost", "  parse %s (oa_nmea_parse), median" % t,
                statistics.median(types[t]), "instr", how)
    fig.add("m3.epoch_align.median", "Cortex-M3 cost", "  alignment (oa_align_sentence, all lines), median",
            statistics.median(e["align"] for e in ep), "instr", how)
    est = [e["est"] for e in ep]
    solves = [x for x in est if x > 10 * statistics.median(est)] or est
    fig.add("m3.estimator.median", "Cortex-M3 cost", "  estimator update (oa_nav_gps), median", statistics.median(est),
            "instr", how)
    fig.add("m3.estimator.max", "Cortex-M3 cost", "  estimator update, max", max(est), "instr", how)
    fig.add("m3.estimator.solves", "Cortex-M3 cost", "  epochs with an LS solve (of %d)" % len(ep), len(solves),
            "epochs", how)
    # CPU load: instructions per second of drive, the average second and the worst one.
    per_second = {}
    for tick, app_cost, _, _, _ in samples:
        per_second[tick // 10] = per_second.get(tick // 10, 0) + app_cost
    for e in epochs:
        per_second[e["tick"] // 10] = per_second.get(e["tick"] // 10, 0) + e["app"]
    mean_ips = sum(per_second.values()) / len(per_second)
    worst_ips = max(per_second.values())
    load_how = ("instructions of every oa_app_poll in a second of drive x %.2f cycles/instruction (assumed: flash "
                "wait states, taken branches) / clock" % CYCLES_PER_INSTRUCTION)
    fig.add("m3.instr_per_s.mean", "Cortex-M3 cost", "instructions per second of drive, mean", round(mean_ips),
            "instr/s", how)
    fig.add("m3.instr_per_s.max", "Cortex-M3 cost", "instructions per second of drive, worst second", worst_ips,
            "instr/s", how)
    for mhz in (16, 120):
        for name, ips in (("mean", mean_ips), ("max", worst_ips)):
            load = 100.0 * ips * CYCLES_PER_INSTRUCTION / (mhz * 1e6)
            fig.add("m3.load_%dmhz.%s" % (mhz, name), "Cortex-M3 cost",
                    "CPU load at %d MHz, %s" % (mhz, "mean" if name == "mean" else "worst second"),
                    round(load, 2), "%", load_how)
    fig.add("m3.qemu_wall_s", "Cortex-M3 cost", "QEMU wall time of the run", round(wall, 2), "s", how)
    return head, end


# The thesis' window LS (oa_app_vehicle_config OA_VEHICLE_THESIS, oa_app.h's enum order) on the
# same drive: the default profile above runs the vehicle filter, which never solves.
OA_VEHICLE_THESIS = 2


def m3_window_ls(args, host, work, fig):
    src = args.source
    elf = os.path.join(src, "build", "cortex-m3", "tools", "bench", "stm32", "oneaxis-bench.elf")
    wdir = os.path.join(work, "window")
    os.makedirs(wdir, exist_ok=True)
    feedmod.convert(os.path.join(work, "drive.log"), os.path.join(wdir, "bench.feed"), profile=OA_VEHICLE_THESIS)
    r = run(qemu_cmd(elf), cwd=wdir, timeout=QEMU_TIMEOUT_S + 10)
    text = r.stdout + r.stderr
    with open(os.path.join(wdir, "bench.qemu.out"), "w") as f:
        f.write(text)
    est, end = [], None
    for line in text.splitlines():
        if line.startswith("E "):
            est.append(int(line.split()[6]))
        elif line.startswith("#END"):
            end = dict(kv.split("=") for kv in line.split()[1:])
    if end is None or not est:
        raise BenchError("oneaxis-bench.elf (thesis profile) printed no complete run (see %s/bench.qemu.out)" % wdir)
    if int(end["mismatches"]) != 0:
        raise BenchError("oneaxis-bench.elf (thesis profile): the timed split differs from oa_app at %s samples" %
                         end["mismatches"])
    # a solve epoch costs tens of times a plain one (the window strategy solves every 3 s)
    plain = statistics.median(est)
    solves = [x for x in est if x > 5 * plain]
    how = ("oneaxis-bench.elf as [1], the feed headed by a P record: oa_app_vehicle_config(OA_VEHICLE_THESIS), "
           "window LS every 3 s, 2 states; oa_nav_gps of the epochs costing over 5x the median (the solves)")
    if solves:
        fig.add("m3.window_ls.median", "Cortex-M3 cost", "thesis window strategy: epoch with an LS solve, median",
                statistics.median(solves), "instr", how, "<= 10000", statistics.median(solves) <= 10000)
        fig.add("m3.window_ls.max", "Cortex-M3 cost", "thesis window strategy: epoch with an LS solve, max",
                max(solves), "instr", how)
    else:
        how += ("; no solve: the board image builds the thesis' LS strategies out (OA_WITH_LS_STRATEGIES 0, "
                "hal/stm32f2/oa_board_options.h), so the thesis profile is refused and the feed runs the default")
    fig.add("m3.window_ls.solves", "Cortex-M3 cost", "thesis window strategy: epochs with a solve (of %d)" % len(est),
            len(solves), "epochs", how)


# ---------------------------------------------------------------- 2. Footprint

def parse_footprint(text, image):
    res = {"modules": {}}
    for line in text.splitlines():
        m = re.match(r"\s+(\S+)\s+(\d+)\s+(\d+)\s+(\d+)$", line)
        if m and m.group(1) != "module":
            res["modules"][m.group(1)] = (int(m.group(2)), int(m.group(3)), int(m.group(4)))
        m = re.match(r"%s: flash=(\d+) ram=(\d+)" % re.escape(image), line)
        if m:
            res["flash"], res["ram"] = int(m.group(1)), int(m.group(2))
        m = re.match(r"%s: worst-case stack=(\d+) bytes of (\d+)" % re.escape(image), line)
        if m:
            res["stack_worst"], res["stack_size"] = int(m.group(1)), int(m.group(2))
    return res


def board_defines(src):
    """The -D options the board build compiles the core with (hal/stm32f2/CMakeLists.txt sets
    them on oa_base), read from build/cortex-m3's compile_commands.json, not restated here."""
    with open(os.path.join(src, "build", "cortex-m3", "compile_commands.json")) as f:
        for entry in json.load(f):
            if entry["file"].endswith(os.path.join("firmware", "oa_app.c")):
                cmd = entry.get("command") or " ".join(entry.get("arguments", []))
                # shlex, not split(): -DOA_OPTIONS_FILE=\"...\" is shell-quoted in the command
                return [t for t in (shlex.split(cmd) if "command" in entry else entry["arguments"])
                        if t.startswith("-D")]
    raise BenchError("build/cortex-m3/compile_commands.json has no firmware/oa_app.c")


def sizeof_app(src, work, cpu):
    """sizeof(oa_app_t) as the target compiler lays it out: a probe object's symbol size (cpu
    "host": the host gcc with the core's defaults, no board options)."""
    probe = os.path.join(work, "sizeof_probe.c")
    with open(probe, "w") as f:
        f.write('#include "oa_app.h"\nchar oa_bench_sizeof_app[sizeof(oa_app_t)];\n')
    obj = os.path.join(work, "sizeof_probe_%s.o" % cpu)
    cc = ["gcc", "-O2"] if cpu == "host" else ["arm-none-eabi-gcc", "-mcpu=%s" % cpu, "-mthumb", "-Os"] + board_defines(src)
    run(cc + ["-I", os.path.join(src, "firmware"), "-I", os.path.join(src, "drivers"), "-c", probe, "-o", obj])
    out = run(["nm" if cpu == "host" else "arm-none-eabi-nm", "-S", obj]).stdout
    for line in out.splitlines():
        p = line.split()
        if p[-1] == "oa_bench_sizeof_app":
            return int(p[1], 16)
    raise BenchError("sizeof probe: no symbol in %s" % obj)


def footprint(args, host, work, fig, seconds):
    src = args.source
    m3 = os.path.join(src, "build", "cortex-m3")
    tool = os.path.join(src, "hal", "stm32f2", "tools", "footprint.py")
    img = {}
    for image in ("oneaxis.elf",):
        r = run([sys.executable, tool, "--elf", os.path.join(m3, "hal", "stm32f2", image), "--objdir", m3,
                 "--check-stack"])
        with open(os.path.join(work, "footprint-%s.txt" % image), "w") as f:
            f.write(r.stdout)
        img = parse_footprint(r.stdout, image)
    how_img = "hal/stm32f2/tools/footprint.py on build/cortex-m3/hal/stm32f2/oneaxis.elf (arm-none-eabi-size -A)"
    fig.add("fp.image.flash", "Footprint", "image oneaxis.elf (M3): flash", img["flash"], "B", how_img, "<= 32768",
            img["flash"] <= 32768)
    fig.add("fp.image.ram", "Footprint", "image oneaxis.elf (M3): RAM incl. stack", img["ram"], "B", how_img, "<= 8192",
            img["ram"] <= 8192)
    core_names = set()
    for d in ("firmware", "drivers"):
        core_names |= {os.path.splitext(n)[0] for n in os.listdir(os.path.join(src, d)) if n.endswith(".c")}
    kept = [v for k, v in img["modules"].items() if k in core_names]
    core_linked = sum(t + d for t, d, _ in kept)
    fig.add("fp.core_linked.m3.flash", "Footprint", "core + drivers linked in the M3 image: flash", core_linked, "B",
            "sum of the kept firmware/ and drivers/ input sections in oneaxis.map (footprint.py per module)",
            "<= 16384", core_linked <= 16384)
    for cpu in ("cortex-m3", "cortex-m0"):
        libs = sorted(os.path.join(dp, n) for dp, _, fs in os.walk(os.path.join(src, "build", cpu))
                      for n in fs if n in ("liboa_base.a", "liboa_core.a", "liboa_drivers.a", "liboa_app.a"))
        if not libs:
            raise BenchError("no core libraries under build/%s" % cpu)
        tot = run(["arm-none-eabi-size", "-t"] + libs).stdout.strip().splitlines()[-1].split()
        text, data, bss = int(tot[0]), int(tot[1]), int(tot[2])
        short = cpu.replace("cortex-", "")
        fig.add("fp.core_all.%s.flash" % short, "Footprint", "core + drivers, all objects (%s): flash" % short.upper(),
                text + data, "B", "arm-none-eabi-size -t liboa_base.a liboa_core.a liboa_drivers.a liboa_app.a (build/%s, before --gc-sections)"
                % cpu)
        app = sizeof_app(src, work, cpu)
        fig.add("fp.sizeof_app.%s" % short, "Footprint", "sizeof(oa_app_t), board options (%s)" % short.upper(), app, "B",
                "nm -S of a probe object (char[sizeof(oa_app_t)]) from arm-none-eabi-gcc -mcpu=%s with the board's "
                "core options from build/cortex-m3" % cpu, "<= 2500", app <= 2500)
        fig.add("fp.core_ram.%s" % short, "Footprint", "core RAM (%s): the oa_app_t handle + static data" %
                short.upper(), app + data + bss, "B",
                "sizeof(oa_app_t) from arm-none-eabi-gcc -mcpu=%s (nm -S of a probe object) with the board's core "
                "options (%s, from build/cortex-m3) + the libraries' .data/.bss" % (cpu, " ".join(board_defines(src))))
    fig.add("fp.sizeof_app.host", "Footprint", "sizeof(oa_app_t), host defaults (x86-64)", sizeof_app(src, work, "host"),
            "B", "nm -S of the same probe object from the host gcc -O2, oa_config.h's defaults (every option on)")
    fig.add("fp.stack.worst", "Footprint", "worst-case stack (call graphs, nested IRQs)", img["stack_worst"], "B",
            "footprint.py: -fstack-usage + -fcallgraph-info=su, deepest chain from main + each handler + exception "
            "frames, of .stack=%d" % img["stack_size"])
    # Measured high-water mark: the production HIL image on a simulated drive (painted stack).
    hil = os.path.join(m3, "hal", "stm32f2", "oneaxis-hil.elf")
    log = os.path.join(work, "hil.log")
    run([host["oneaxis"], "simulate", "--scenario", "car-highway", "--seconds", str(seconds), "-o", log])
    r = run([sys.executable, os.path.join(src, "tests", "qemu", "qemu_run.py"), "--elf", hil, "--mode", "hil",
             "--events", log, "--out", os.path.join(work, "hil.qemu.out"), "--timeout", str(30 + seconds)],
            timeout=60 + seconds)
    end = None
    for line in r.stdout.splitlines():
        if line.startswith("#END"):
            end = dict(kv.split("=") for kv in line.split()[1:])
    if end is None:
        raise BenchError("oneaxis-hil.elf printed no #END line:\n" + r.stdout[-2000:])
    how_hil = ("stack_used of oneaxis-hil.elf's #END line (stack painted 0xC0FFEE55 at reset) after a %d s "
               "car-highway drive on QEMU (tests/qemu/qemu_run.py --mode hil)" % seconds)
    fig.add("fp.stack.measured", "Footprint", "measured stack high-water mark", int(end["stack_used"]), "B", how_hil)
    how_cost = ("the image's own TIM5 hook (hal/stm32f2/main.c), from the same #END line: a cross-check of the "
                "bench image's figures on the production code path")
    fig.add("fp.image.poll_cost_max", "Footprint", "production HIL image: longest oa_app_poll",
            int(end["poll_cost_max"]), "instr", how_cost)
    if "sample_cost_max" in end:
        fig.add("fp.image.sample_cost_max", "Footprint", "production HIL image: longest sample step",
                int(end["sample_cost_max"]), "instr", how_cost)


# ---------------------------------------------------------------- 3. Host throughput

def host_throughput(args, host, work, fig, seconds, runs):
    log = os.path.join(work, "host-drive.log")
    run([host["oneaxis"], "simulate", "--scenario", "car-highway", "--seconds", str(seconds), "-o", log])
    walls, cpus = [], []
    for _ in range(runs):
        wall, cpu, _ = timed([host["oneaxis"], "replay", log, "--quiet"])
        walls.append(wall)
        cpus.append(cpu)
    med, med_cpu = statistics.median(walls), statistics.median(cpus)
    how = ("`oneaxis replay LOG --quiet` (whole process, log read included) on `oneaxis simulate --scenario "
           "car-highway --seconds %d`, median of %d run(s), CPU = user + sys of the child (getrusage); %s" %
           (seconds, runs, host["host_build"]))
    fig.add("host.replay.cpu_s", "Host throughput", "replay of the simulated drive, CPU time", round(med_cpu, 3), "s",
            how)
    fig.add("host.replay.x_realtime", "Host throughput", "replay speed (CPU time)",
            round(seconds / max(med_cpu, 1e-3)), "x real time", how, ">= 100000",
            seconds / max(med_cpu, 1e-3) >= 100000)
    fig.add("host.replay.wall_s", "Host throughput", "replay of the simulated drive, wall clock", round(med, 3), "s",
            how)
    fig.add("host.replay.x_realtime_wall", "Host throughput", "replay speed (wall clock)", round(seconds / med),
            "x real time", how)
    cg = os.path.join(work, "callgrind.out")
    r = run(["valgrind", "--tool=callgrind", "--callgrind-out-file=%s" % cg, host["oneaxis"], "replay", log,
             "--quiet"])
    m = re.search(r"Collected : (\d+)", r.stderr)
    if not m:
        raise BenchError("callgrind printed no 'Collected' line")
    total = int(m.group(1))
    ann = run(["callgrind_annotate", "--inclusive=yes", cg]).stdout
    poll = None
    for line in ann.splitlines():
        mm = re.match(r"\s*([\d,]+)\s.*\boa_app_poll\b", line)
        if mm:
            poll = int(mm.group(1).replace(",", ""))
            break
    if poll is None:
        raise BenchError("callgrind_annotate shows no oa_app_poll")
    how_cg = "valgrind --tool=callgrind, same log and binary (x86-64 instructions, machine-noise free)"
    fig.add("host.callgrind.total_instr", "Host throughput", "replay, instructions (whole process)", total, "instr",
            how_cg)
    fig.add("host.callgrind.poll_instr_per_sample", "Host throughput", "oa_app_poll inclusive, per sample",
            round(poll / (seconds * 10.0)), "instr", how_cg + "; callgrind_annotate --inclusive=yes")


# ---------------------------------------------------------------- 4. NMEA vs gpsd

def nmea_files(data, quick):
    gpsd = os.path.join(data, "gpsd")
    names = []
    with open(os.path.join(gpsd, "INDEX.tsv")) as f:
        for row in f.read().splitlines()[1:]:
            cols = row.split("\t")
            if len(cols) > 2 and cols[2] == "nmea":
                names.append(os.path.join(gpsd, cols[0]))
    genivi_dir = os.path.join(data, "genivi-nmea")
    genivi = ["20100411_Geko_Regensburg.txt", "munich-gps.nmea"]
    if not quick:
        genivi.insert(0, "20100403_Z205_Switzerland.txt")
    return {"gpsd": names, "genivi-nmea": [os.path.join(genivi_dir, n) for n in genivi]}


def strip_comments(paths, out):
    """The same bytes for both decoders: every line starting with '#' removed, the rest as is."""
    n = 0
    with open(out, "wb") as o:
        for p in paths:
            with open(p, "rb") as f:
                for line in f.read().splitlines(keepends=True):
                    if not line.startswith(b"#"):
                        o.write(line)
                        n += len(line)
    return n


def timed_stdin(cmd, path, runs):
    """Median CPU time (user + sys) of cmd fed path on stdin, and its last stdout."""
    cpus, last = [], None
    for _ in range(runs):
        with open(path, "rb") as f:
            _, cpu, r = timed(cmd, stdin=f)
        cpus.append(cpu)
        last = r.stdout
    return statistics.median(cpus), last


def nmea_vs_gpsd(args, host, work, fig, runs):
    data = os.environ.get("ONEAXIS_SHARED_DATA") or os.path.join(args.source, "..", "shared", "data")
    sets = nmea_files(data, args.quick)
    for name, paths in sets.items():
        missing = [p for p in paths if not os.path.isfile(p)]
        if missing or not paths:
            raise BenchError("NMEA data missing: %s" % (missing or name))
        blob = os.path.join(work, "nmea-%s.bin" % name)
        size = strip_comments(paths, blob)
        ours_wall, out = timed_stdin([host["oneaxis"], "bench", "--parse-stdin"], blob, runs)
        m = re.search(rb"bytes=(\d+) lines=(\d+) parsed=(\d+) .* ns=(\d+)", out)
        if not m or int(m.group(1)) != size:
            raise BenchError("oneaxis bench --parse-stdin: unexpected output %r" % out[:200])
        gpsd_wall, gout = timed_stdin(["gpsdecode"], blob, runs)
        reports = gout.count(b'"class":"TPV"')
        how = ("%d files of %s/, '#' lines stripped, %d bytes, %d lines fed on stdin to both processes; CPU time "
               "(user + sys, getrusage), median of %d run(s); ours: `oneaxis bench --parse-stdin` (oa_line + oa_nmea), gpsd: `gpsdecode` "
               "(JSON out, %d TPV)" % (len(paths), name, size, int(m.group(2)), runs, reports))
        key = name.replace("-nmea", "")
        fig.add("nmea.%s.ours_MBps" % key, "NMEA vs gpsd", "%s: our reader+parsers (process)" % name,
                round(size / ours_wall / 1e6, 2), "MB/s", how)
        fig.add("nmea.%s.ours_inproc_MBps" % key, "NMEA vs gpsd", "%s: our reader+parsers (parse loop only)" % name,
                round(size / (int(m.group(4)) / 1e9) / 1e6, 2), "MB/s", how.split(";")[0] + "; clock_gettime around "
                "the byte loop (CLOCK_PROCESS_CPUTIME_ID)")
        fig.add("nmea.%s.gpsd_MBps" % key, "NMEA vs gpsd", "%s: gpsdecode (process)" % name,
                round(size / gpsd_wall / 1e6, 2), "MB/s", how)
        fig.add("nmea.%s.ratio" % key, "NMEA vs gpsd", "%s: ours / gpsdecode" % name, round(gpsd_wall / ours_wall, 2),
                "x", how, ">= 10", gpsd_wall / ours_wall >= 10)


# ---------------------------------------------------------------- 5. Fixed vs double

def fixed_vs_double(args, host, work, fig, seconds, reps):
    tree = host["tree"]
    exe = os.path.join(tree, "tests", "bench", "bench_fixed_double")
    out = run([exe, str(seconds), str(reps)]).stdout
    with open(os.path.join(work, "fixed_vs_double.txt"), "w") as f:
        f.write(out)
    how = ("tests/bench/fixed_vs_double.cpp: oa_nav (Q32) vs ref::Nav (double, tests/reference/ref_nav.cpp) on "
           "scenario::generate, %d s, median of %d, CPU ns per sample (CLOCK_THREAD_CPUTIME_ID); %s" % (seconds, reps,
                                                                                   host["host_build"]))
    n = 0
    for line in out.splitlines():
        m = re.match(r"fixed-vs-double strategy=(\S+) .*fixed_ns_per_sample=([\d.]+) double_ns_per_sample=([\d.]+) "
                     r"fixed_over_double=([\d.]+)", line)
        if m:
            s = m.group(1)
            fig.add("fxd.%s.fixed_ns" % s, "Fixed vs double", "%s: fixed core per sample" % s, float(m.group(2)),
                    "ns", how)
            fig.add("fxd.%s.double_ns" % s, "Fixed vs double", "%s: double reference per sample" % s,
                    float(m.group(3)), "ns", how)
            fig.add("fxd.%s.ratio" % s, "Fixed vs double", "%s: fixed time / double time" % s, float(m.group(4)),
                    "x", how)
            n += 1
    if n == 0:
        raise BenchError("bench_fixed_double printed no figure")
    ref = os.path.join(tree, "tests", "reference", "reference_deviation")
    r = subprocess.run([ref], capture_output=True, text=True, timeout=300)
    with open(os.path.join(work, "reference_deviation.txt"), "w") as f:
        f.write(r.stdout + r.stderr)
    how_ref = "reference_deviation (tests/reference, 3610 s seeded input): max |fixed - double| over every sample"
    lines = 0
    for line in r.stdout.splitlines():
        m = re.match(r"reference-deviation strategy=(\S+) speed_mps=(\S+) bias_mps2=(\S+) distance_m=(\S+)", line)
        if m:
            s = m.group(1)
            for i, (k, u) in enumerate((("speed", "m/s"), ("bias", "m/s^2"), ("distance", "m"))):
                fig.add("fxd.%s.dev_%s" % (s, k), "Fixed vs double", "%s: max deviation %s" % (s, k),
                        float(m.group(2 + i)), u, how_ref)
            lines += 1
        m = re.match(r"reference-deviation-3state strategy=(\S+) speed_mps=(\S+) bias_mps2=(\S+) "
                     r"bias_rate_mps3=(\S+) distance_m=(\S+)", line)
        if m:
            s = m.group(1)
            for i, (k, u) in enumerate((("speed", "m/s"), ("bias", "m/s^2"), ("bias_rate", "m/s^3"),
                                        ("distance", "m"))):
                fig.add("fxd.3state.%s.dev_%s" % (s, k), "Fixed vs double", "%s, 3-state: max deviation %s" % (s, k),
                        float(m.group(2 + i)), u, how_ref)
    if lines == 0 or r.returncode != 0:
        raise BenchError("reference_deviation failed (exit %d):\n%s" % (r.returncode, r.stdout[-2000:]))


# ---------------------------------------------------------------- output

def machine_info():
    def first(cmd):
        try:
            r = subprocess.run(cmd, capture_output=True, text=True)
            return (r.stdout + r.stderr).splitlines()[0].strip()
        except (OSError, IndexError):
            return "not found"
    model = "unknown"
    with open("/proc/cpuinfo") as f:
        for line in f:
            if line.startswith("model name"):
                model = line.split(":", 1)[1].strip()
                break
    return {"nproc": os.cpu_count(), "cpu": model, "kernel": platform.release(), "gcc": first(["gcc", "--version"]),
            "arm-none-eabi-gcc": first(["arm-none-eabi-gcc", "--version"]),
            "qemu": first(["qemu-system-arm", "--version"]), "valgrind": first(["valgrind", "--version"]),
            "gpsdecode": first(["gpsdecode", "-V"]), "g++": first(["g++", "--version"])}


def fmt_value(v):
    if isinstance(v, float) and abs(v) >= 100:
        v = int(round(v))
    if isinstance(v, float):
        return ("%.3g" % v) if abs(v) < 0.01 and v != 0 else ("%.2f" % v).rstrip("0").rstrip(".")
    if isinstance(v, int):
        return "{:,}".format(v).replace(",", " ")
    return str(v)


def print_table(result):
    rows = result["figures"]
    print("oneaxis bench (%s mode)" % result["mode"])
    for k, v in result["machine"].items():
        print("  %-18s %s" % (k, v))
    section, methods = None, []
    print()
    print("| figure | value | unit | target | met | how (see below) |")
    print("|---|---|---|---|---|---|")
    for r in rows:
        if r["section"] != section:
            section = r["section"]
            print("| **%s** | | | | | |" % section)
        if r["method"] not in methods:
            methods.append(r["method"])
        met = "" if r["met"] is None else ("yes" if r["met"] else "NO")
        print("| %s | %s | %s | %s | %s | [%d] |" % (r["label"], fmt_value(r["value"]), r["unit"], r["target"] or "",
                                                   met, methods.index(r["method"]) + 1))
    print()
    for i, m in enumerate(methods):
        print("[%d] %s" % (i + 1, m))


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--source", required=True)
    ap.add_argument("--oneaxis", required=True)
    ap.add_argument("--json", action="store_true")
    ap.add_argument("--quick", action="store_true")
    args = ap.parse_args()
    for tool in ("cmake", "qemu-system-arm", "arm-none-eabi-gcc", "valgrind", "callgrind_annotate", "gpsdecode"):
        if shutil.which(tool) is None:
            sys.exit("oneaxis bench: %s not found (tools/deps.sh installs it)" % tool)
    mode = "quick" if args.quick else "full"
    work = os.path.join(args.source, "build", "bench", mode)
    os.makedirs(work, exist_ok=True)
    drive_s = 60 if args.quick else 3600
    t0 = time.perf_counter()
    fig = Figures()
    tty = sys.stderr.isatty()  # progress only on a terminal, never in a pipe or a test

    def step(k, what):
        if tty:
            sys.stderr.write("\r\033[Koneaxis bench: %s (step %d of 6, %.0f s)" % (what, k, time.perf_counter() - t0))
            sys.stderr.flush()

    try:
        step(1, "building the trees")
        host = build_trees(args, work)
        step(2, "Cortex-M3 instructions under QEMU")
        m3_cost(args, host, work, fig, drive_s)
        m3_window_ls(args, host, work, fig)
        step(3, "footprint")
        footprint(args, host, work, fig, 30 if args.quick else 120)
        step(4, "host throughput")
        host_throughput(args, host, work, fig, drive_s, 1 if args.quick else 5)
        step(5, "NMEA parsing vs gpsd")
        nmea_vs_gpsd(args, host, work, fig, 1 if args.quick else 5)
        step(6, "fixed vs double")
        fixed_vs_double(args, host, work, fig, 120 if args.quick else 3610, 1 if args.quick else 7)
    except (BenchError, subprocess.TimeoutExpired) as e:
        sys.stderr.write("%soneaxis bench: %s\n" % ("\r\033[K" if tty else "", e))
        return 1
    if tty:
        sys.stderr.write("\r\033[K")
    result = {"mode": mode, "machine": machine_info(), "seconds": round(time.perf_counter() - t0, 1),
              "cycles_per_instruction": CYCLES_PER_INSTRUCTION, "figures": fig.rows}
    with open(os.path.join(work, "bench.json"), "w") as f:
        json.dump(result, f, indent=1)
    if args.json:
        print(json.dumps(result, indent=1))
    else:
        print_table(result)
        print("\nbench took %.1f s; raw outputs in %s" % (result["seconds"], work))
    return 0


if __name__ == "__main__":
    sys.exit(main())

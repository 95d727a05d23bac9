#!/usr/bin/python3
"""Footprint of the STM32 image: flash and RAM per module and in total, and the worst-case
stack depth from GCC's -fcallgraph-info=su call graphs (.ci files).

Usage: footprint.py --elf IMAGE.elf --objdir BUILD_DIR [--size arm-none-eabi-size] [--out FILE]
           [--budget-flash BYTES --budget-ram BYTES]

Flash = .isr_vector + .text + .ARM.exidx + .data (its load image); RAM = .data + .bss +
.stack. Per module sizes are the input sections the linker kept (from the .map next to
the image), so they add up to the image. Stack: the deepest call chain from main plus
the handlers that can nest on top of it (each handler adds its own chain and an 8-word
exception frame); a cycle in the graph is reported, never hidden. Exits 1 when a budget
is given and exceeded.
"""
import argparse
import collections
import os
import re
import subprocess
import sys

FLASH_SECTIONS = (".isr_vector", ".text", ".ARM.exidx", ".data")
RAM_SECTIONS = (".data", ".bss", ".stack")
# Handlers and the order they can nest in (lowest priority first: each may be preempted
# by the ones after it). See board.h BOARD_PRIO_*.
HANDLERS = ("stm32_tim2_irq", "stm32_usart3_irq", "stm32_usart1_irq")
FAULT = "stm32_fault_handler"
EXCEPTION_FRAME = 32
# Indirect calls: the function pointers the image installs. The USART receive path calls
# only the byte sinks; every other indirect call is the app calling a HAL callback.
INDIRECT_TARGETS = {"stm32_usart_rx_irq": ("gps_sink", "hil_sink")}
# The navigator dispatches a GPS speed through its table of strategy updates
# (firmware/oa_nav.c gps_updates): every oa_nav_<strategy>_gps_update linked in.
INDIRECT_PATTERNS = {"oa_nav_gps": re.compile(r"oa_nav_\w+_gps_update$"),
                     "strategy_gps_update": re.compile(r"oa_nav_\w+_gps_update$")}
INDIRECT_DEFAULT = ("hal_serial_write", "hal_gps_write", "hal_can_send", "hal_set_led")


def section_sizes(size_tool, elf):
    out = subprocess.run([size_tool, "-A", elf], check=True, capture_output=True, text=True).stdout
    sizes = {}
    for line in out.splitlines():
        parts = line.split()
        if len(parts) >= 2 and parts[0].startswith(".") and parts[1].isdigit():
            sizes[parts[0]] = int(parts[1])
    return sizes


def module_name(path):
    base = os.path.basename(path)
    m = re.search(r"\(([^)]+)\)$", base)
    if m:
        base = m.group(1)
    base = re.sub(r"\.(c\.obj|c\.o|obj|o)$", "", base)
    if "lib_a-" in base or base.startswith("lib") or "libgcc" in path or "libc" in path:
        return "libc/libgcc"
    return base


def map_modules(map_path):
    """Sum kept input sections per module: {module: {'flash': n, 'ram': n}}."""
    totals = collections.defaultdict(lambda: {"text": 0, "data": 0, "bss": 0})
    in_map = False
    pending = None
    out_section = None
    with open(map_path) as f:
        for line in f:
            if line.startswith("Linker script and memory map"):
                in_map = True
                continue
            if not in_map:
                continue
            m = re.match(r"^(\.[A-Za-z_.]+)\s", line)
            if m and not line.startswith(" "):
                out_section = m.group(1)
            m = re.match(r"^ (\.[^\s]+|COMMON)\s*$", line)
            if m:
                pending = m.group(1)
                continue
            m = re.match(r"^ (\.[^\s]+|COMMON)?\s+0x([0-9a-f]+)\s+0x([0-9a-f]+)\s+(\S.*)$", line)
            if m and (m.group(1) or pending):
                size = int(m.group(3), 16)
                obj = m.group(4).strip()
                pending = None
                if size == 0 or out_section is None or obj.startswith("*"):
                    continue
                kind = {".isr_vector": "text", ".text": "text", ".ARM.exidx": "text",
                        ".data": "data", ".bss": "bss"}.get(out_section)
                if kind:
                    totals[module_name(obj)][kind] += size
            else:
                pending = None
    return totals


def parse_ci(objdir):
    """Nodes {name: (bytes, qualifier)} and edges {name: set(callee)} from all .ci files."""
    nodes, edges = {}, collections.defaultdict(set)
    for root, _, files in os.walk(objdir):
        for fn in files:
            if not fn.endswith(".ci"):
                continue
            text = open(os.path.join(root, fn), errors="replace").read()
            for m in re.finditer(r'node:\s*\{\s*title:\s*"([^"]+)"\s*label:\s*"([^"]*)"', text):
                title, label = m.group(1), m.group(2)
                sm = re.search(r"(\d+) bytes \((\w+)", label)
                if sm:
                    nodes[title] = (int(sm.group(1)), sm.group(2))
                elif title not in nodes:
                    nodes[title] = None  # external: declared only
            for m in re.finditer(r'edge:\s*\{\s*sourcename:\s*"([^"]+)"\s*targetname:\s*"([^"]+)"', text):
                edges[m.group(1)].add(m.group(2))
    return nodes, edges


def worst_path(nodes, edges, root):
    """(bytes, path, notes) of the deepest chain from root; cycles and unknowns noted."""
    notes = set()
    memo = {}

    def callees(name):
        out = set(edges.get(name, ()))
        if any(c.startswith("__indirect_call") for c in out):
            out = {c for c in out if not c.startswith("__indirect_call")}
            short = name.rsplit(":", 1)[-1]
            if short in INDIRECT_PATTERNS:
                out |= {n for n in nodes if INDIRECT_PATTERNS[short].search(n.rsplit(":", 1)[-1])}
            else:
                targets = INDIRECT_TARGETS.get(short, INDIRECT_DEFAULT)
                out |= {n for n in nodes if n.rsplit(":", 1)[-1] in targets}
        return out

    def visit(name, stack):
        if name in stack:
            notes.add("cycle through " + name)
            return 0, [name + "(cycle)"]
        if name in memo:
            return memo[name]
        info = nodes.get(name)
        own = 0
        if info is None:
            if name not in nodes:
                notes.add("no stack info: " + name)
        else:
            own = info[0]
            if info[1] != "static":
                notes.add("%s frame is %s" % (name, info[1]))
        best, best_path = 0, []
        for callee in sorted(callees(name)):
            depth, path = visit(callee, stack | {name})
            if depth > best or not best_path:
                best, best_path = depth, path
        memo[name] = (own + best, [name] + best_path)
        return memo[name]

    depth, path = visit(root, frozenset())
    return depth, path, sorted(notes)


def library_frames(objdump, elf, names):
    """{function: bytes} pushed or reserved by each linked libc/libgcc function, from its
    disassembly (they carry no .ci): push/stmdb register count x 4 plus sub sp, #imm."""
    out = subprocess.run([objdump, "-d", "--no-show-raw-insn", elf], check=True, capture_output=True,
                         text=True).stdout
    frames, current = {}, None
    for line in out.splitlines():
        m = re.match(r"^[0-9a-f]+ <([^>]+)>:$", line)
        if m:
            current = m.group(1) if m.group(1) in names else None
            continue
        if current is None:
            continue
        m = re.search(r"\t(push(?:\.w)?|stmdb(?:\.w)?)\t(?:sp!, )?\{([^}]*)\}", line)
        if m and (m.group(1).startswith("push") or "sp!" in line):
            frames[current] = frames.get(current, 0) + 4 * len(m.group(2).split(","))
        m = re.search(r"\tsub(?:\.w|w)?\tsp, (?:sp, )?#(\d+)", line)
        if m:
            frames[current] = frames.get(current, 0) + int(m.group(1))
        # a pre-indexed store that moves sp (libgcc's __aeabi_uldivmod: strd ip, lr, [sp, #-16]!)
        m = re.search(r"\tstr[a-z.]*\t[^\[]*\[sp, #-(\d+)\]!", line)
        if m:
            frames[current] = frames.get(current, 0) + int(m.group(1))
    return frames


# Library helpers that call a function with a call graph of its own (hal/stm32f2/libc_min.c
# defines __udivmoddi4, which libgcc's division wrappers call): the callee's chain joins the
# allowance, since no .ci edge leads to it.
LIBRARY_CALLS = {"__aeabi_uldivmod": "__udivmoddi4", "__aeabi_ldivmod": "__udivmoddi4"}


def functions_without_graph(nm, elf, nodes):
    """Functions in the image that no .ci file describes (libc/libgcc helpers)."""
    out = subprocess.run([nm, elf], check=True, capture_output=True, text=True).stdout
    known = {n.rsplit(":", 1)[-1] for n, info in nodes.items() if info is not None}
    names = set()
    for line in out.splitlines():
        parts = line.split()
        if len(parts) == 3 and parts[1] in "Tt" and parts[2] not in known and not parts[2].startswith("$"):
            names.add(parts[2])
    return names


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--elf", required=True)
    ap.add_argument("--objdir", required=True)
    ap.add_argument("--size", default="arm-none-eabi-size")
    ap.add_argument("--out")
    ap.add_argument("--budget-flash", type=int)
    ap.add_argument("--budget-ram", type=int)
    ap.add_argument("--check-stack", action="store_true", help="fail when the worst case exceeds .stack")
    args = ap.parse_args()

    lines = []
    worst = None
    sizes = section_sizes(args.size, args.elf)
    flash = sum(sizes.get(s, 0) for s in FLASH_SECTIONS)
    ram = sum(sizes.get(s, 0) for s in RAM_SECTIONS)
    name = os.path.basename(args.elf)
    map_path = os.path.splitext(args.elf)[0] + ".map"
    if os.path.exists(map_path):
        lines.append("%s: per module (kept sections, bytes)" % name)
        lines.append("  %-24s %7s %6s %6s" % ("module", "text", "data", "bss"))
        mods = map_modules(map_path)
        for mod, t in sorted(mods.items(), key=lambda kv: -(kv[1]["text"] + kv[1]["data"] + kv[1]["bss"])):
            lines.append("  %-24s %7d %6d %6d" % (mod, t["text"], t["data"], t["bss"]))
    lines.append("%s: sections %s" % (name, " ".join("%s=%d" % (k, v) for k, v in sorted(sizes.items())
                                                  if k in FLASH_SECTIONS + RAM_SECTIONS)))
    lines.append("%s: flash=%d ram=%d (stack %d included)" % (name, flash, ram, sizes.get(".stack", 0)))

    nodes, edges = parse_ci(args.objdir)
    libs = library_frames(args.size.replace("size", "objdump"), args.elf,
                          functions_without_graph(args.size.replace("size", "nm"), args.elf, nodes))
    # Library helpers are leaves or call one another (__aeabi_ldivmod -> __udivmoddi4): their
    # frames summed bound any chain of them, added once on top of the deepest C chain.
    lib_allowance = sum(libs.values())
    for callee in sorted({c for w, c in LIBRARY_CALLS.items() if w in libs and c not in libs and c in nodes}):
        depth, _, _ = worst_path(nodes, edges, callee)
        libs[callee] = depth
        lib_allowance += depth
    lines.append("%s: library frames (no call graph; summed as an allowance of %d bytes): %s" % (
        name, lib_allowance, " ".join("%s=%d" % kv for kv in sorted(libs.items())) or "none"))
    if nodes:
        total = lib_allowance
        for root in ("main",) + HANDLERS:
            depth, path, notes = worst_path(nodes, edges, root)
            frame = 0 if root == "main" else EXCEPTION_FRAME
            total += depth + frame
            lines.append("%s: stack %-18s %5d bytes%s: %s%s" % (
                name, root, depth, " +%d frame" % frame if frame else "", " > ".join(p.rsplit("/", 1)[-1] for p in path),
                ("  [" + "; ".join(notes) + "]") if notes else ""))
        lines.append("%s: worst-case stack=%d bytes of %d (main + nested %s + library allowance)" % (
            name, total, sizes.get(".stack", 0), " + ".join(HANDLERS)))
        worst = total
    else:
        lines.append("%s: no .ci call graphs under %s" % (name, args.objdir))

    text = "\n".join(lines) + "\n"
    sys.stdout.write(text)
    if args.out:
        with open(args.out, "w") as f:
            f.write(text)
    status = 0
    if args.check_stack and (worst is None or worst > sizes.get(".stack", 0)):
        print("%s: FAIL worst-case stack %s > .stack %d" % (name, worst, sizes.get(".stack", 0)))
        status = 1
    if args.budget_flash is not None and flash > args.budget_flash:
        print("%s: FAIL flash %d > budget %d" % (name, flash, args.budget_flash))
        status = 1
    if args.budget_ram is not None and ram > args.budget_ram:
        print("%s: FAIL ram %d > budget %d" % (name, ram, args.budget_ram))
        status = 1
    return status


if __name__ == "__main__":
    sys.exit(main())

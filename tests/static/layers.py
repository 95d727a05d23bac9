#!/usr/bin/env python3
"""The layers of docs/architecture.md, checked (test static.layers).

    base     firmware/: oa_err.h, oa_config.h and the modules of ONEAXIS_BASE_SOURCES
             (firmware/CMakeLists.txt: oa_fix, oa_ring, oa_checksum)       -> nothing
    core     every other firmware/ module (the processing modules)          -> base
    drivers  drivers/                                                       -> base
    app      firmware/ modules of ONEAXIS_APP_SOURCES (oa_app)              -> core, drivers, base
    hal      hal/<board>/                                                   -> app and below
    tools    tools/                                                         -> anything

Two checks, each failing the test:
  includes  every `#include "..."` in firmware/ drivers/ hal/ tools/ resolves to a file of the
            tree; an include of a layer its file may not use (a higher layer, or the sibling
            of core/drivers) is a violation;
  libraries `cmake --graphviz` of a fresh configure (--cmake-graph): the link graph of the
            oa_* libraries has no cycle and every link goes to a layer the library may use.

Usage: layers.py SOURCE_DIR [--cmake-graph]     check the tree
       layers.py --self-test                     plant violations in a temp tree, expect failures
"""
import os
import re
import shutil
import subprocess
import sys
import tempfile

# What each layer may include or link (itself included).
ALLOWED = {
    "base": {"base"},
    "core": {"base", "core"},
    "drivers": {"base", "drivers"},
    "app": {"base", "core", "drivers", "app"},
    "hal": {"base", "core", "drivers", "app", "hal"},
    "tools": {"base", "core", "drivers", "app", "hal", "tools"},
}
# Headers of the base that have no .c (so are not in ONEAXIS_BASE_SOURCES).
BASE_HEADER_ONLY = {"oa_err", "oa_config"}
# The libraries and their layers (the CMake targets of firmware/, drivers/, hal/).
LIBRARY_LAYER = {
    "oa_base": "base", "oa_core": "core", "oa_drivers": "drivers", "oa_app": "app",
    "oa_hal_linux": "hal", "oa_hal_replay": "hal",
}
SCANNED = ("firmware", "drivers", "hal", "tools")
SOURCE_EXT = (".c", ".h", ".cpp", ".hpp")
INCLUDE_RE = re.compile(r'^\s*#\s*include\s+"([^"]+)"', re.M)


def cmake_list(src, name):
    """The file stems of set(NAME ...) in firmware/CMakeLists.txt."""
    with open(os.path.join(src, "firmware", "CMakeLists.txt")) as f:
        text = f.read()
    m = re.search(r"set\(\s*%s\s+([^)]*)\)" % re.escape(name), text)
    if m is None:
        raise SystemExit("layers: no set(%s ...) in firmware/CMakeLists.txt" % name)
    return {os.path.splitext(os.path.basename(t))[0] for t in m.group(1).split()}


def layer_of(src, rel, base, app):
    top = rel.split(os.sep)[0]
    stem = os.path.splitext(os.path.basename(rel))[0]
    if top == "firmware":
        if stem in base or stem in BASE_HEADER_ONLY:
            return "base"
        return "app" if stem in app else "core"
    return {"drivers": "drivers", "hal": "hal", "tools": "tools"}.get(top)


def sources(src):
    for top in SCANNED:
        for root, _, files in os.walk(os.path.join(src, top)):
            for n in sorted(files):
                if n.endswith(SOURCE_EXT):
                    yield os.path.relpath(os.path.join(root, n), src)


def check_includes(src):
    base = cmake_list(src, "ONEAXIS_BASE_SOURCES")
    app = cmake_list(src, "ONEAXIS_APP_SOURCES")
    files = sorted(sources(src))
    by_name = {}
    for rel in files:
        by_name.setdefault(os.path.basename(rel), []).append(rel)
    errors, edges = [], set()
    for rel in files:
        mine = layer_of(src, rel, base, app)
        with open(os.path.join(src, rel), errors="replace") as f:
            text = f.read()
        for m in INCLUDE_RE.finditer(text):
            inc = m.group(1)
            line = text.count("\n", 0, m.start()) + 1
            here = os.path.normpath(os.path.join(os.path.dirname(rel), inc))
            if os.path.isfile(os.path.join(src, here)):
                target = here  # beside the includer (or a relative path)
            else:
                cands = by_name.get(os.path.basename(inc), [])
                if not cands:
                    continue  # not ours (a system or generated header)
                # hal/ and tools/ headers are private to their folder unless one of a lower layer
                target = cands[0]
            theirs = layer_of(src, target, base, app)
            if theirs is None:
                continue
            edges.add((mine, theirs))
            if theirs not in ALLOWED[mine]:
                errors.append("%s:%d: includes %s (%s layer) from the %s layer, which may use only %s"
                              % (rel, line, target, theirs, mine, ", ".join(sorted(ALLOWED[mine]))))
    return errors, edges, len(files)


def find_cycle(graph):
    """One cycle of a directed graph {node: {succ}} as a list, or None."""
    state = {}

    def visit(n, path):
        state[n] = 1
        path.append(n)
        for s in sorted(graph.get(n, ())):
            if state.get(s) == 1:
                return path[path.index(s):] + [s]
            if s not in state:
                c = visit(s, path)
                if c:
                    return c
        path.pop()
        state[n] = 2
        return None

    for n in sorted(graph):
        if n not in state:
            c = visit(n, [])
            if c:
                return c
    return None


def parse_dot(path):
    """The oa_* library link graph of a cmake --graphviz file: {target: {target}}."""
    names, graph = {}, {}
    with open(path) as f:
        text = f.read()
    for m in re.finditer(r'"(node\d+)"\s*\[\s*label\s*=\s*"([^"]+)"', text):
        names[m.group(1)] = m.group(2)
    for m in re.finditer(r'"(node\d+)"\s*->\s*"(node\d+)"', text):
        a, b = names.get(m.group(1)), names.get(m.group(2))
        if a in LIBRARY_LAYER and b in LIBRARY_LAYER:
            graph.setdefault(a, set()).add(b)
    for n in names.values():
        if n in LIBRARY_LAYER:
            graph.setdefault(n, set())
    return graph


def check_libraries(graph):
    errors = []
    for a in sorted(graph):
        for b in sorted(graph[a]):
            if LIBRARY_LAYER[b] not in ALLOWED[LIBRARY_LAYER[a]]:
                errors.append("library %s (%s layer) links %s (%s layer)"
                              % (a, LIBRARY_LAYER[a], b, LIBRARY_LAYER[b]))
    cyc = find_cycle(graph)
    if cyc:
        errors.append("library cycle: " + " -> ".join(cyc))
    for need in ("oa_base", "oa_core", "oa_drivers", "oa_app"):
        if need not in graph:
            errors.append("library %s missing from the CMake graph" % need)
    return errors


def cmake_graph(src):
    with tempfile.TemporaryDirectory(prefix="oa-layers-") as tmp:
        dot = os.path.join(tmp, "oneaxis.dot")
        r = subprocess.run(["cmake", "-S", src, "-B", os.path.join(tmp, "b"), "-DONEAXIS_TESTS=OFF",
                            "--graphviz=" + dot], stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True)
        if r.returncode != 0:
            raise SystemExit("layers: cmake configure failed:\n" + r.stdout)
        return parse_dot(dot)


def check(src, with_cmake):
    errors, edges, n = check_includes(src)
    layer_graph = {}
    for a, b in edges:
        if a != b:
            layer_graph.setdefault(a, set()).add(b)
    cyc = find_cycle(layer_graph)
    if cyc:
        errors.append("layer cycle through includes: " + " -> ".join(cyc))
    print("layers: %d files, %d include edges between layers: %s" % (
        n, sum(len(v) for v in layer_graph.values()),
        " ".join("%s->%s" % (a, b) for a in sorted(layer_graph) for b in sorted(layer_graph[a]))))
    if with_cmake:
        graph = cmake_graph(src)
        errors += check_libraries(graph)
        print("layers: libraries: " + "; ".join(
            "%s -> %s" % (a, ", ".join(sorted(graph[a])) or "nothing") for a in sorted(graph)))
    for e in errors:
        print("layers: FAIL: " + e)
    if not errors:
        print("layers: OK")
    return not errors


def self_test(src):
    """Copy the checked folders, plant one violation at a time, expect each to be caught."""
    ok = True
    plants = [
        ("drivers/oa_accel.c", '#include "oa_nav.h"\n', "drivers include core"),
        ("firmware/oa_fix.c", '#include "oa_ring.h"\n#include "oa_line.h"\n', "base includes core"),
        ("firmware/oa_nmea.c", '#include "oa_app.h"\n', "core includes app"),
        ("firmware/oa_nav.c", '#include "oa_garmin.h"\n', "core includes a driver"),
        ("firmware/oa_app.c", '#include "oa_replay.h"\n', "app includes a HAL"),
    ]
    with tempfile.TemporaryDirectory(prefix="oa-layers-self-") as tmp:
        for top in SCANNED:
            shutil.copytree(os.path.join(src, top), os.path.join(tmp, top),
                            ignore=shutil.ignore_patterns("build", "__pycache__"))
        errors, _, _ = check_includes(tmp)
        if errors:
            print("layers: self-test: the clean copy already fails:\n  " + "\n  ".join(errors))
            return False
        for rel, text, what in plants:
            p = os.path.join(tmp, rel)
            with open(p) as f:
                orig = f.read()
            with open(p, "w") as f:
                f.write(orig + text)
            errors, _, _ = check_includes(tmp)
            caught = any(e.startswith(rel + ":") for e in errors)
            print("layers: self-test: %s (%s): %s" % (what, rel, "caught" if caught else "MISSED"))
            ok &= caught
            with open(p, "w") as f:
                f.write(orig)
    # The library graph: a cycle, and a link up a layer.
    for graph, what in (({"oa_base": set(), "oa_core": {"oa_base", "oa_drivers"}, "oa_drivers": {"oa_core"},
                          "oa_app": {"oa_core"}}, "library cycle core <-> drivers"),
                        ({"oa_base": {"oa_app"}, "oa_core": {"oa_base"}, "oa_drivers": {"oa_base"},
                          "oa_app": {"oa_core", "oa_drivers"}}, "base links app"),
                        ({"oa_base": set(), "oa_core": {"oa_base"}, "oa_drivers": {"oa_base"},
                          "oa_app": {"oa_core", "oa_drivers"}, "oa_hal_linux": {"oa_hal_replay"},
                          "oa_hal_replay": {"oa_hal_linux"}}, "library cycle within a layer")):
        errs = check_libraries(graph)
        caught = bool(errs) and ("cycle" not in what or any(e.startswith("library cycle") for e in errs))
        print("layers: self-test: %s: %s" % (what, "caught (" + "; ".join(errs) + ")" if caught else "MISSED"))
        ok &= caught
    clean = {"oa_base": set(), "oa_core": {"oa_base"}, "oa_drivers": {"oa_base"},
             "oa_app": {"oa_core", "oa_drivers"}, "oa_hal_linux": {"oa_core"}}
    if check_libraries(clean):
        print("layers: self-test: the clean library graph fails: %s" % check_libraries(clean))
        ok = False
    print("layers: self-test " + ("OK" if ok else "FAIL"))
    return ok


def main(argv):
    if "--self-test" in argv:
        src = os.path.normpath(os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", ".."))
        args = [a for a in argv if a != "--self-test"]
        return 0 if self_test(args[0] if args else src) else 1
    args = [a for a in argv if not a.startswith("--")]
    if len(args) != 1:
        print(__doc__)
        return 2
    return 0 if check(args[0], "--cmake-graph" in argv) else 1


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))

#!/usr/bin/python3
"""deps_lists.py - each package set of tools/deps.sh against what its presets' CMake configure finds.

    deps_lists.py SOURCE_DIR WORK_DIR

Issue 15 item 1: `tools/demo.sh` failed on a fresh Debian 12 because the demo set lacked a
package the host-release configure needs. So, for each set and the presets it serves:

  demo   the presets tools/demo.sh configures (its `cmake --preset NAME` lines)
  test   the presets tools/test.sh configures
  build  host-release and cortex-m3 (the command and the board image; tools/deps.sh says so)

every preset is configured afresh in WORK_DIR with `--trace-format=json-v1`, and every
find_package / pkg_check_modules / find_program / find_library / find_path call made from the
project's own CMake files (the calls the preset's options actually reach), plus the C compiler,
is resolved to the file it found (the cache variable, `pkg-config --path`, the package's config
file) and that file to its Debian package (`dpkg -S`). The package must be in the set, pulled
in by it (Depends/Pre-Depends of installed packages, alternatives and Provides counted), or part
of the fresh machine (gcc, cmake, git and Debian's required/essential packages). A call the
check cannot resolve is a failure too, so a new kind of lookup cannot slip past it.
Then a planted fault: the build set without libgpiod-dev must be caught, naming the call.

Prints "deps-lists: ... OK" and exits 0, or one "deps-lists: FAIL ..." line per finding and 1.
"""
import json
import os
import re
import shutil
import subprocess
import sys

SRC = os.path.abspath(sys.argv[1])
WORK = os.path.abspath(sys.argv[2])
FIND_CMDS = ("find_package", "pkg_check_modules", "find_program", "find_library", "find_path")
BASE = ("gcc", "cmake", "git")  # what the README says a fresh machine has


def sh(*cmd, **kw):
    return subprocess.run(cmd, capture_output=True, text=True, **kw)


def deps_set(name):
    p = sh(os.path.join(SRC, "tools", "deps.sh"), "--list", name)
    if p.returncode != 0 or not p.stdout.split():
        sys.exit("deps-lists: FAIL tools/deps.sh --list %s: exit %d %s" % (name, p.returncode, p.stderr.strip()))
    return p.stdout.split()


def script_presets(script):
    """The presets a script configures, and the deps.sh set it asks for."""
    text = open(os.path.join(SRC, script)).read()
    presets = re.findall(r"^\s*cmake (?:--workflow )?--preset ([\w-]+)", text, re.M)
    sets = re.findall(r"^\s*tools/deps\.sh (\w+)", text, re.M)
    if not presets or len(sets) != 1:
        sys.exit("deps-lists: FAIL %s: expected `tools/deps.sh SET` once and `cmake --preset NAME` (found sets %s, "
                 "presets %s)" % (script, sets, presets))
    return sets[0], sorted(set(presets))


def installed_graph():
    """package -> set of packages it needs; virtual -> providers; the base packages."""
    fmt = "${Package}\t${Essential}\t${Priority}\t${Depends}, ${Pre-Depends}\t${Provides}\t${db:Status-Abbrev}\n"
    out = sh("dpkg-query", "-W", "-f", fmt).stdout
    deps, provides, base = {}, {}, set(BASE)
    for line in out.splitlines():
        f = line.split("\t")
        if len(f) < 6 or not f[5].startswith("ii"):
            continue
        pkg = f[0]
        names = set()
        for alt in f[3].replace("|", ",").split(","):
            n = alt.strip().split(" ")[0].split(":")[0]
            if n:
                names.add(n)
        deps[pkg] = names
        for pv in f[4].split(","):
            n = pv.strip().split(" ")[0].split(":")[0]
            if n:
                provides.setdefault(n, set()).add(pkg)
        if f[1] == "yes" or f[2] == "required":
            base.add(pkg)
    return deps, provides, base


def closure(roots, deps, provides):
    seen, todo = set(), list(roots)
    while todo:
        p = todo.pop()
        if p in seen:
            continue
        seen.add(p)
        todo.extend(provides.get(p, ()))
        todo.extend(deps.get(p, ()))
    return seen


def owner(path):
    """The Debian package that ships path (usrmerge: /usr/bin and /bin both tried)."""
    cands = [path, os.path.realpath(path)]
    if not path:
        return None
    for c in list(cands):
        if c.startswith("/usr/"):
            cands.append(c[4:])
        else:
            cands.append("/usr" + c)
    for c in cands:
        p = sh("dpkg", "-S", c)
        if p.returncode == 0 and ":" in p.stdout:
            return p.stdout.splitlines()[0].split(":")[0].split(",")[0].strip()
    return None


def configure(preset):
    """Configure preset afresh; its find calls from the project's files and its cache."""
    bdir = os.path.join(WORK, preset)
    shutil.rmtree(bdir, ignore_errors=True)
    os.makedirs(bdir)
    trace = os.path.join(WORK, preset + ".trace.json")
    p = sh("cmake", "--preset", preset, "-B", bdir, "--trace-format=json-v1", "--trace-redirect=" + trace, cwd=SRC)
    if p.returncode != 0:
        sys.exit("deps-lists: FAIL cmake --preset %s does not configure here: %s" % (preset, p.stderr[-600:]))
    calls = []
    for line in open(trace):
        d = json.loads(line)
        f = d.get("file", "")
        if d.get("cmd", "").lower() in FIND_CMDS and f.startswith(SRC + os.sep) and os.sep + "build" + os.sep not in f[len(SRC):]:
            calls.append((os.path.relpath(f, SRC), d["line"], d["cmd"].lower(), d["args"]))
    cache = {}
    for line in open(os.path.join(bdir, "CMakeCache.txt")):
        m = re.match(r"^([^#/][^:=]*):[A-Z]+=(.*)$", line.rstrip("\n"))
        if m:
            cache[m.group(1)] = m.group(2)
    # the compiler CMake settled on (a toolchain file sets it without caching it)
    for root, _, files in os.walk(os.path.join(bdir, "CMakeFiles")):
        if "CMakeCCompiler.cmake" in files:
            m = re.search(r'set\(CMAKE_C_COMPILER "([^"]+)"\)', open(os.path.join(root, "CMakeCCompiler.cmake")).read())
            if m:
                cache["CMAKE_C_COMPILER"] = m.group(1)
    return calls, cache


KEYWORDS = {"REQUIRED", "QUIET", "IMPORTED_TARGET", "GLOBAL", "NO_CMAKE_PATH", "NO_CMAKE_ENVIRONMENT_PATH"}


def resolve(call, cache):
    """[(what, file)] the call found; raises ValueError when it cannot be told."""
    where, line, cmd, args = call
    if cmd in ("find_program", "find_library", "find_path"):
        v = cache.get(args[0], "")
        if not v or v.endswith("-NOTFOUND"):
            return []  # not found: an optional lookup that found nothing needs no package
        return [(args[0], v)]
    if cmd == "pkg_check_modules":
        prefix, out = args[0], []
        if cache.get(prefix + "_FOUND") != "1":
            return []
        for mod in args[1:]:
            if mod in KEYWORDS:
                continue
            mod = re.split(r"[<>=]", mod)[0]
            p = sh(cache.get("PKG_CONFIG_EXECUTABLE", "pkg-config"), "--path", mod)
            if p.returncode != 0 or not p.stdout.strip():
                raise ValueError("pkg-config --path %s failed" % mod)
            out.append((mod, p.stdout.strip()))
        return out
    if cmd == "find_package":
        name = args[0]
        if name == "PkgConfig":
            return [("pkg-config", cache["PKG_CONFIG_EXECUTABLE"])]
        d = cache.get(name + "_DIR", "")
        if d and not d.endswith("-NOTFOUND"):
            for f in sorted(os.listdir(d)):
                if f.lower() in (name.lower() + "config.cmake", name.lower() + "-config.cmake"):
                    return [(name, os.path.join(d, f))]
        raise ValueError("find_package(%s): no %s_DIR config file in the cache (teach deps_lists.py this one)"
                         % (name, name))
    raise ValueError("unknown call " + cmd)


def check(set_name, pkgs, presets, traces, graph, quiet=False):
    deps, provides, base = graph
    have = closure(set(pkgs) | base, deps, provides)
    findings = []
    for preset in presets:
        calls, cache = traces[preset]
        found = []
        for call in calls:
            try:
                found += [(call, what, path) for what, path in resolve(call, cache)]
            except ValueError as e:
                findings.append("%s: %s:%d %s: %s" % (preset, call[0], call[1], call[2], e))
        found.append((("(compiler)", 0, "CMAKE_C_COMPILER", []), "C compiler", cache.get("CMAKE_C_COMPILER", "")))
        for call, what, path in found:
            pkg = owner(path)
            if pkg is None:
                findings.append("%s: %s:%d %s found %s (%s), which no Debian package ships" %
                                (preset, call[0], call[1], call[2], what, path))
            elif pkg not in have:
                findings.append("set '%s' (preset %s): %s:%d %s(%s) needs %s from Debian package %s, which the set "
                                "neither lists nor pulls in" % (set_name, preset, call[0], call[1], call[2], what,
                                                                 path, pkg))
            elif not quiet:
                print("deps-lists: %-5s %-12s %s:%d %s %s -> %s" % (set_name, preset, call[0], call[1], call[2],
                                                                     what, pkg))
    return findings


def main():
    os.makedirs(WORK, exist_ok=True)
    jobs = [("build", ["host-release", "cortex-m3"])]
    for script in ("tools/demo.sh", "tools/test.sh"):
        set_name, presets = script_presets(script)
        jobs.append((set_name, presets))
    traces = {}
    for _, presets in jobs:
        for p in presets:
            if p not in traces:
                traces[p] = configure(p)
    graph = installed_graph()
    findings = []
    for set_name, presets in jobs:
        findings += check(set_name, deps_set(set_name), presets, traces, graph)
    # the planted fault: the build set as it was before issue 15 (no libgpiod-dev) is caught
    planted = [p for p in deps_set("build") if p != "libgpiod-dev"]
    caught = check("build", planted, ["host-release"], traces, graph, quiet=True)
    if not any("libgpiod-dev" in f and "hal/linux/CMakeLists.txt" in f for f in caught):
        findings.append("planted fault not caught: the build set without libgpiod-dev passed (%s)" % caught)
    for f in findings:
        print("deps-lists: FAIL " + f)
    if findings:
        return 1
    print("deps-lists: %d sets over %d presets (%s): every package their configure finds is listed or pulled in; "
          "the planted fault (build without libgpiod-dev) caught; OK" %
          (len(jobs), len(traces), ", ".join(sorted(traces))))
    return 0


if __name__ == "__main__":
    sys.exit(main())

#!/usr/bin/python3
"""man_generator.py - tools/dist/mkman.sh and usage2man.awk on help texts made to be awkward.

    man_generator.py --source DIR --work DIR

A stand-in `oneaxis` (a sh script, so nothing but the generator is under test) prints a
command list and per-command help with: a synopsis over several lines and a second form, a
bracket group too long to keep whole, options with continued help, a paragraph, and text roff
would take as its own (a leading '.', a leading "'", backslashes, "\\fB"). Checked:
  page      groff -man -ww renders it with no warning, and the rendered text has every
            word of every help line, in order, as printed (nothing eaten as a roff request,
            every '-' an ASCII hyphen-minus);
  errors    a command whose --help exits non-zero, and a --help with no command list, stop
            mkman.sh with a message naming the binary (and the command), and leave no page.
Prints "man-generator: ..." and exits 0, or "man-generator: FAIL ..." and 1.
"""
import argparse
import os
import re
import subprocess
import sys

MAIN = """usage: oneaxis COMMAND [OPTIONS]   (oneaxis COMMAND --help for its options)

commands:
  demo      a command with everything: --opt VALUE [--flag] ...
  plain     one usage line
  version   print the version
"""
DEMO = r"""usage: oneaxis demo FILE [--opt VALUE] [--flag] [--mode a|b|c] [--range FROM:TO]...
                    [--nested X [--inner Y]] [--sentence this group is much longer than forty characters so it may break]
       oneaxis demo --list

  what it does, in a paragraph of text
  that goes on here
.this line starts with a dot
'and this one with a quote
  a path C:\dir\file and \fB not bold

  --opt VALUE       the option's help
                    continued on a second line
  --flag            a flag
  -x                a short one
"""
PLAIN = "usage: oneaxis plain [--json]\n"


def fail(msg):
    print("man-generator: FAIL " + msg)
    sys.exit(1)


def fake(path, main=MAIN, broken=None):
    """A stand-in oneaxis: the help texts above; `broken` --help exits 3."""
    with open(path, "w") as f:
        f.write("#!/bin/sh\n")
        f.write("case \"$1\" in\n")
        f.write("--help) cat <<'EOF'\n%sEOF\n;;\n" % main)
        for name, text in (("demo", DEMO), ("plain", PLAIN)):
            if name == broken:
                f.write("%s) echo broken >&2; exit 3;;\n" % name)
            else:
                f.write("%s) cat <<'EOF'\n%sEOF\n;;\n" % (name, text))
        f.write("version) echo 'oneaxis 9.9';;\nesac\n")
    os.chmod(path, 0o755)


def words(text):
    return text.split()


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--source", required=True)
    ap.add_argument("--work", required=True)
    a = ap.parse_args()
    os.makedirs(a.work, exist_ok=True)
    mkman = os.path.join(a.source, "tools/dist/mkman.sh")
    exe = os.path.join(a.work, "oneaxis")
    page = os.path.join(a.work, "oneaxis.1")

    fake(exe)
    p = subprocess.run(["sh", mkman, exe, "9.9", page], stdout=subprocess.PIPE, stderr=subprocess.PIPE)
    if p.returncode != 0:
        fail("mkman.sh on the stand-in: exit %d: %s" % (p.returncode, p.stderr.decode()))
    g = subprocess.run(["groff", "-man", "-Tutf8", "-ww", "-P-cbou", page], stdout=subprocess.PIPE,
                       stderr=subprocess.PIPE, env=dict(os.environ, LC_ALL="C.UTF-8"))
    if g.returncode != 0 or g.stderr:
        fail("groff: exit %d: %s" % (g.returncode, g.stderr.decode()[:400]))
    out = g.stdout.decode()
    if "\u2010" in out or "\u2212" in out:
        fail("a '-' rendered as a Unicode hyphen or minus sign (it would not copy as typed)")
    rendered = words(re.sub(r"\n\S.*\n", "\n", out))  # running heads aside, word by word
    flat = " ".join(rendered)
    checked = 0
    for text in (MAIN.split("commands:")[1], DEMO, PLAIN):
        for line in text.splitlines():
            line = line.strip()
            if line.startswith("usage: "):
                line = line[len("usage: "):]
            if not line:
                continue
            if " ".join(words(line)) not in flat:
                fail("the rendered page lacks the help line %r" % line)
            checked += 1
    if not re.search(r"^   oneaxis demo$", out, re.M) or not re.search(r"^   oneaxis plain$", out, re.M):
        fail("no section per command")
    print("man-generator page: %d help lines all on the rendered page as printed, no groff warning, "
          "ASCII hyphens" % checked)

    fake(exe, broken="demo")
    p = subprocess.run(["sh", mkman, exe, "9.9", page + ".x"], stdout=subprocess.PIPE, stderr=subprocess.PIPE)
    err = p.stderr.decode()
    if p.returncode == 0 or "%s demo --help exits non-zero" % exe not in err or os.path.exists(page + ".x") \
            or os.path.exists(page + ".x.tmp"):
        fail("a failing 'demo --help': exit %d, %r, page left: %s" % (p.returncode, err,
                                                                    os.path.exists(page + ".x")))
    fake(exe, main="usage: oneaxis COMMAND\n")
    q = subprocess.run(["sh", mkman, exe, "9.9", page + ".y"], stdout=subprocess.PIPE, stderr=subprocess.PIPE)
    err2 = q.stderr.decode()
    if q.returncode == 0 or "lists no commands" not in err2 or exe not in err2 or os.path.exists(page + ".y"):
        fail("a --help with no command list: exit %d, %r" % (q.returncode, err2))
    print("man-generator errors: %s | %s" % (err.strip(), err2.strip()))
    print("man-generator: OK")
    return 0


if __name__ == "__main__":
    sys.exit(main())

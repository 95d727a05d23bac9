#!/usr/bin/env bash
# `oneaxis fault` on bad options and files: exit 2 with one line and a usage hint for an
# option, exit 1 for a file, nothing on stdout; and the same seed gives the same bytes.
# Usage: cli_errors.sh ONEAXIS CLEAN_LOG WORKDIR
set -euo pipefail
bin=$1 clean=$2 work=$3
mkdir -p "$work"
fail=0 n=0
expect() { # CODE PATTERN ARGS...
  local code=$1 pat=$2; shift 2
  n=$((n + 1))
  set +e
  "$bin" fault "$@" >"$work/out" 2>"$work/err"
  local rc=$?
  set -e
  if [ $rc -ne "$code" ] || [ -s "$work/out" ] || ! grep -q -- "$pat" "$work/err"; then
    echo "FAIL: oneaxis fault $*: exit $rc (want $code), stderr: $(head -2 "$work/err")"
    fail=$((fail + 1))
  fi
}
expect 2 "--kind is required" "$clean" "$work/x.log"
expect 2 "known KIND" --kind nosuch "$clean" "$work/x.log"
expect 2 "known KIND" --kind outage:abc "$clean" "$work/x.log"
expect 2 "known KIND" --kind outage:10:0 "$clean" "$work/x.log"
expect 2 "IN and OUT are required" --kind outage "$clean"
expect 2 "unknown option" --kind outage --bogus "$clean" "$work/x.log"
expect 2 "seconds > 0" --kind outage --seconds -1 "$clean" "$work/x.log"
expect 2 "unsigned integer" --kind corrupt --seed x "$clean" "$work/x.log"
expect 1 "No such file" --kind outage "$work/missing.log" "$work/x.log"
printf 'not a log\n' >"$work/bad.log"
expect 1 "not a oneaxis log" --kind outage "$work/bad.log" "$work/x.log"
# the log is read by the replay's own reader: its errors, named by file and line
printf '#oneaxis-log 1\n0 A 0 1\n5 Q x\n' >"$work/q.log"
expect 1 "q.log:3: unknown record type 'Q'" --kind outage "$work/q.log" "$work/x.log"
printf '#oneaxis-log 1\n0 A 0 x\n' >"$work/m.log"
expect 1 "m.log:2: malformed A record" --kind outage "$work/m.log" "$work/x.log"
printf '#oneaxis-log 1\n9 A 0 1\n5 A 1 1\n' >"$work/b.log"
expect 1 "b.log:3: time goes backwards" --kind outage "$work/b.log" "$work/x.log"
printf '#oneaxis-log 1\n0 A 0 1\n9 A 1 2' >"$work/t.log"
expect 1 "t.log:3: truncated last line" --kind outage "$work/t.log" "$work/x.log"
# deterministic: same seed same bytes, another seed other bytes
"$bin" fault --kind corrupt --seed 3 "$clean" "$work/a.log" 2>/dev/null
"$bin" fault --kind corrupt --seed 3 "$clean" "$work/b.log" 2>/dev/null
"$bin" fault --kind corrupt --seed 4 "$clean" "$work/c.log" 2>/dev/null
n=$((n + 2))
cmp -s "$work/a.log" "$work/b.log" || { echo "FAIL: same seed, different output"; fail=$((fail + 1)); }
! cmp -s "$work/a.log" "$work/c.log" || { echo "FAIL: other seed, same output"; fail=$((fail + 1)); }
# the CLI conventions (issue 15): --opt=value is --opt value; '-' is standard input and output
"$bin" fault --kind=corrupt --seed=3 "$clean" "$work/d.log" 2>/dev/null
"$bin" fault --kind corrupt --seed 3 - - <"$clean" >"$work/e.log" 2>/dev/null
n=$((n + 2))
cmp -s "$work/a.log" "$work/d.log" || { echo "FAIL: --kind=corrupt --seed=3 differs from --kind corrupt --seed 3"; fail=$((fail + 1)); }
cmp -s "$work/a.log" "$work/e.log" || { echo "FAIL: fault - - differs from fault IN OUT"; fail=$((fail + 1)); }
expect 2 "takes no value" --list=1
echo "fault-cli: $n checks, $fail failed"
[ $fail -eq 0 ]

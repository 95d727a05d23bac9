#!/usr/bin/env bash
# `oneaxis nmea` command-line contract: a missing file or a bad option prints one clear
# line plus the usage on stderr and exits 2; a good file exits 0 and ends with counters
# that agree with the sentence lines printed.
set -uo pipefail
: "${ONEAXIS_PYTHON:?the Python interpreter of the build (ctest sets it from the CMake variable ONEAXIS_PYTHON)}"
oneaxis=$1 data=$2
fail=0
check_exit2() {
  local what=$1; shift
  local err rc
  err=$("$oneaxis" nmea "$@" 2>&1 >/dev/null); rc=$?
  if [ $rc -ne 2 ] || ! grep -q '^usage: oneaxis nmea' <<<"$err"; then
    echo "FAIL $what: exit $rc, stderr: $err"; fail=1
  else
    echo "ok   $what: exit 2, '$(head -1 <<<"$err")'"
  fi
}
check_exit2 "missing file" /nonexistent/file.nmea
check_exit2 "bad option" "$data/gpsd/garmin15x.log" --bogus
check_exit2 "no file"
out=$("$oneaxis" nmea "$data/gpsd/garmin15x.log" --json) || { echo "FAIL: good file exit $?"; exit 1; }
n_sent=$(grep -c '"class":"sentence"' <<<"$out")
n_cnt=$(tail -1 <<<"$out" | "$ONEAXIS_PYTHON" -c 'import json,sys; print(json.load(sys.stdin)["sentences"])')
if [ "$n_sent" != "$n_cnt" ]; then echo "FAIL: $n_sent sentence lines but counters say $n_cnt"; fail=1
else echo "ok   garmin15x.log: $n_sent sentence objects, counters agree"; fi
# every output line is valid JSON
if ! "$ONEAXIS_PYTHON" -c 'import json,sys; [json.loads(l) for l in sys.stdin]' <<<"$out"; then
  echo "FAIL: invalid JSON line"; fail=1
fi
exit $fail

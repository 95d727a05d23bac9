#!/usr/bin/env bash
# run_pty.sh ONEAXIS WORKDIR - `oneaxis run` live on this machine: the GPS over a socat pty
# pair fed one epoch per second from a simulated drive, the ADC from an IIO-shaped file tree
# that changes every sample period. Then its --record is replayed on the host, and the
# replay's serial output must be byte-identical to the live run's. This is the board-to-host
# determinism claim of docs/log-format.md, checked through the real termios and timerfd
# paths. (PPS and CAN need the VM: tests/vm.)
set -euo pipefail
oneaxis=${1:?usage: run_pty.sh ONEAXIS WORKDIR}
work=${2:?usage: run_pty.sh ONEAXIS WORKDIR}
here=$(cd "$(dirname "$0")" && pwd)
command -v socat >/dev/null || { echo "run_pty: FAIL: socat missing (tools/deps.sh test)" >&2; exit 1; }
rm -rf "$work"
mkdir -p "$work/iio:device0"
iio=$work/iio:device0
echo 2048 > "$iio/in_voltage0_raw"
echo 1.220703125 > "$iio/in_voltage_scale"
"$oneaxis" simulate --scenario car-level --seconds 20 -o "$work/sim.log" >/dev/null
"$here/../vm/make-feed.sh" "$work/sim.log" "$work/feed"
# The sampled codes of the drive, one per line, written into the IIO file as the run goes.
awk '$2 == "A" { print $4 }' "$work/sim.log" > "$work/codes"

socat pty,raw,echo=0,link="$work/gps" pty,raw,echo=0,link="$work/feedpty" 2>"$work/socat.err" &
socat_pid=$!
cleanup() { kill "$socat_pid" 2>/dev/null || true; [ -n "${run_pid:-}" ] && kill "$run_pid" 2>/dev/null || true; }
trap cleanup EXIT
for _ in $(seq 50); do [ -e "$work/feedpty" ] && break; sleep 0.1; done
"$oneaxis" run --uart "$work/gps" --baud 4800 --adc "$iio/in_voltage0_raw" --record "$work/run.rec" \
    --nmea-out "$work/run.nmea" --seconds 6 2>"$work/run.err" &
run_pid=$!
exec 3>"$work/feedpty"
sleep 0.3
epoch=0
codes=$(head -60 "$work/codes" | tr '\n' ' ')
set -- $codes
while IFS= read -r line; do
    if [ -z "$line" ]; then
        epoch=$((epoch + 1))
        [ "$epoch" -ge 5 ] && break
        # A second of samples: a new code every 100 ms (the run reads whatever is there).
        for _ in 1 2 3 4 5 6 7 8 9 10; do
            [ $# -gt 0 ] && { echo "$1" > "$iio/in_voltage0_raw"; shift; }
            sleep 0.1
        done
        continue
    fi
    printf '%s\r\n' "$line" >&3
done < "$work/feed"
wait "$run_pid"
run_pid=
exec 3>&-
cat "$work/run.err"
# exit 3: the few seconds of record have no figures (the bias has not converged yet), said in
# one line; the serial output is what is compared here
rc=0
"$oneaxis" replay "$work/run.rec" --quiet --json --nmea-out "$work/replay.nmea" > "$work/replay.json" 2> "$work/replay.err" || rc=$?
cat "$work/replay.err" >&2
if [ "$rc" -ne 0 ] && ! { [ "$rc" -eq 3 ] && grep -q 'no figures: ' "$work/replay.err"; }; then
    echo "run_pty: FAIL: the replay of the record exited $rc" >&2
    exit 1
fi
cat "$work/replay.json"
live=$(grep -c '^\$POAX,' "$work/run.nmea" || true)
[ "$live" -gt 0 ] || { echo "run_pty: FAIL: the live run wrote no \$POAX sentence" >&2; exit 1; }
grep -q 'run: uart .*rx_bytes=[1-9]' "$work/run.err" || { echo "run_pty: FAIL: no UART bytes received" >&2; exit 1; }
if ! cmp -s "$work/run.nmea" "$work/replay.nmea"; then
    echo "run_pty: FAIL: the record does not replay to the live output:" >&2
    diff "$work/run.nmea" "$work/replay.nmea" | head -10 >&2
    exit 1
fi
echo "run_pty: live run and the replay of its --record: $live identical \$POAX sentences ($(wc -c < "$work/run.nmea") bytes)"

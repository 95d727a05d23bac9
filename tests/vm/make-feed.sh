#!/bin/sh
# make-feed.sh LOG OUT - the NMEA lines of a replay log (docs/log-format.md "N" records) as
# the VM's GPS feeder sends them: one block per second of log time, blocks separated by an
# empty line (where the feeder pulses PPS and waits a second).
set -eu
awk '$2 == "N" { sec = int($1 / 1000000); if (seen && sec != prev) print ""; prev = sec; seen = 1;
      sub(/^[0-9]+ N /, ""); print } END { print "" }' "$1" > "$2"

#!/usr/bin/python3
"""The Garmin set-up sentences our driver writes, checked by an independent NMEA parser
(pynmea2, Debian's python3-nmea2): every line must parse with its checksum verified and
be the PGRMO/PGRMC1 sentence Garmin's specification describes."""
import subprocess
import sys

import pynmea2

out = subprocess.run([sys.argv[1]], check=True, capture_output=True).stdout.decode("ascii")
assert out.endswith("\r\n"), "sentences must end in CR LF"
lines = out.split("\r\n")[:-1]
seen = []
for line in lines:
    msg = pynmea2.parse(line, check=True)  # raises ChecksumError on a bad "*hh"
    text = line.split("*")[0][1:]
    seen.append(text)
    print("pynmea2 accepts %-22s checksum %s  %s" % (line, line[-2:], type(msg).__name__))
expected = ["PGRMO,,2", "PGRMO,GPGGA,1", "PGRMO,GPRMC,1", "PGRMO,PGRMV,1", "PGRMO,PGRME,1", "PGRMC1,1"]
if seen != expected:
    print("FAIL: sentences %s, expected %s" % (seen, expected))
    sys.exit(1)
print("OK: %d set-up sentences, all checksums verified by pynmea2" % len(lines))

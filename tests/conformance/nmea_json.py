"""What `oneaxis nmea FILE --json` made of a capture, for the conformance comparisons."""
import json
import subprocess

KN_MPS = 1852.0 / 3600.0


def our_sentences(oneaxis, path):
    """(first parse of each raw sentence by its text, the final counters object)."""
    out = subprocess.run([oneaxis, "nmea", path, "--json"], check=True, capture_output=True, text=True).stdout
    by_raw, counters = {}, None
    for line in out.splitlines():
        obj = json.loads(line)
        if obj["class"] == "sentence":
            by_raw.setdefault(obj["raw"], obj)
        elif obj["class"] == "counters":
            counters = obj
    return by_raw, counters


def decimals(text):
    """Digits after the decimal point of a field as the sentence wrote it."""
    return len(text.split(".", 1)[1]) if "." in text else 0

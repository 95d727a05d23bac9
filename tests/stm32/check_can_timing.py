#!/usr/bin/python3
"""Hold hal/stm32f2's bxCAN bit timing against can-utils' can-calc-bit-timing.

can-calc-bit-timing carries the Linux kernel's algorithm but no bxCAN entry; its flexcan
constants (tseg1 4..16, tseg2 2..8, sjw 4, brp 1..256) are a subset of bxCAN's (tseg1
1..16, tseg2 1..8, brp 1..1024), so wherever the tool finds an exact bit rate ours must
too, with a sample point at least as close to the wanted 87.5 %. The tool's TQ/PrS/PhS1/
PhS2/BRP columns are also checked to give the bit rate they claim.
Usage: check_can_timing.py OUR_CLI CAN_CALC_BIT_TIMING
"""
import subprocess
import sys

CLOCKS = (8000000, 16000000, 24000000, 30000000, 36000000, 42000000, 48000000)
BITRATES = (125000, 250000, 500000, 1000000)
SP = 875


def ours(cli, clock, rate):
    out = subprocess.run([cli, str(clock), str(rate), str(SP)], check=True, capture_output=True, text=True).stdout
    if out.strip() == "none":
        return None
    return {k: int(v, 0) for k, v in (f.split("=") for f in out.split())}


def tool(calc, clock, rate):
    out = subprocess.run([calc, "-q", "-c", str(clock), "-b", str(rate), "-s", str(SP), "flexcan"],
                         capture_output=True, text=True).stdout
    for line in out.splitlines():
        f = line.split()
        if len(f) >= 12 and f[0] == str(rate):
            prs, phs1, phs2, brp, real = int(f[2]), int(f[3]), int(f[4]), int(f[6]), int(f[7])
            return {"tseg1": prs + phs1, "tseg2": phs2, "brp": brp, "real": real}
    return None


def main():
    cli, calc = sys.argv[1], sys.argv[2]
    failures = compared = 0
    for clock in CLOCKS:
        for rate in BITRATES:
            mine, ref = ours(cli, clock, rate), tool(calc, clock, rate)
            ref_exact = ref is not None and ref["real"] == rate and clock % (ref["brp"] * (1 + ref["tseg1"] + ref["tseg2"]) * rate) == 0
            if mine is not None:
                tq = 1 + mine["ts1"] + mine["ts2"]
                ok = (clock == mine["brp"] * tq * rate and 1 <= mine["ts1"] <= 16 and 1 <= mine["ts2"] <= 8
                      and mine["sjw"] == min(4, mine["ts2"]) and mine["btr"] == ((mine["sjw"] - 1) << 24 |
                      (mine["ts2"] - 1) << 20 | (mine["ts1"] - 1) << 16 | (mine["brp"] - 1)))
                if not ok:
                    print("FAIL %d Hz %d bit/s: inconsistent timing %s" % (clock, rate, mine))
                    failures += 1
                    continue
            if ref_exact:
                compared += 1
                rtq = 1 + ref["tseg1"] + ref["tseg2"]
                ref_err = abs((1 + ref["tseg1"]) * 1000 - SP * rtq) / rtq
                if mine is None:
                    print("FAIL %d Hz %d bit/s: can-calc-bit-timing finds %s, we find none" % (clock, rate, ref))
                    failures += 1
                    continue
                tq = 1 + mine["ts1"] + mine["ts2"]
                my_err = abs((1 + mine["ts1"]) * 1000 - SP * tq) / tq
                verdict = "ok" if my_err <= ref_err + 1e-9 else "FAIL"
                if verdict == "FAIL":
                    failures += 1
                print("%s %8d Hz %7d bit/s: ours brp=%d ts1=%d ts2=%d sp=%.1f%%  can-calc brp=%d tseg1=%d tseg2=%d sp=%.1f%%"
                      % (verdict, clock, rate, mine["brp"], mine["ts1"], mine["ts2"], (1 + mine["ts1"]) * 100.0 / tq,
                         ref["brp"], ref["tseg1"], ref["tseg2"], (1 + ref["tseg1"]) * 100.0 / rtq))
            else:
                print("--   %8d Hz %7d bit/s: can-calc-bit-timing has no exact flexcan timing; ours: %s"
                      % (clock, rate, mine if mine else "none"))
    print("%d cases compared with can-calc-bit-timing, %d failures" % (compared, failures))
    return 1 if failures or compared < 10 else 0


if __name__ == "__main__":
    sys.exit(main())

#!/usr/bin/env python3
"""The compile-time checks of the options (test static.options_checks).

firmware/oa_config.h and the module headers refuse a bad option value or combination with an
#error or _Static_assert that names the option. This compiles one translation unit that
includes oa_app.h (and so every module header) with each bad setting and expects the compile
to fail with the option's name in the message; and the good settings (the host's defaults, the
STM32 board's options header, the board with the vehicle filter out) to compile.

Usage: options_checks.py SOURCE_DIR [CC]
"""
import os
import subprocess
import sys
import tempfile

# (defines, text the compiler's error must contain)
BAD = [
    (["OA_UART_RING_SIZE=100"], "OA_UART_RING_SIZE must be a power of two"),
    (["OA_ADC_RING_SIZE=12"], "OA_ADC_RING_SIZE must be a power of two"),
    (["OA_GYRO_RING_SIZE=1"], "OA_GYRO_RING_SIZE must be a power of two"),
    (["OA_WITH_VKF=0", "OA_WITH_VKF_PITCH=1"], "OA_WITH_VKF_PITCH needs OA_WITH_VKF"),
    (["OA_WITH_DR=2"], "every OA_WITH_* is 0 or 1"),
    (["OA_WITH_ASF_EST=-1"], "every OA_WITH_* is 0 or 1"),
    (["OA_LS_EPOCHS_MAX=5"], "OA_LS_EPOCHS_MAX is shorter than the longest window"),
    (["OA_LS_WINDOW_MAX_S=0"], "OA_LS_WINDOW_MAX_S must be 1..255"),
    (["OA_GPS_RATE_HZ=20"], "OA_GPS_RATE_HZ must be 1..OA_SAMPLE_RATE_HZ"),
    (["OA_SAMPLE_RATE_HZ=0"], "OA_SAMPLE_RATE_HZ must be 1..100"),
    (["OA_NMEA_LINE_MAX=40"], "OA_NMEA_LINE_MAX below 82"),
    (["OA_DELAY_BUFFER_SAMPLES=4"], "OA_DELAY_BUFFER_SAMPLES must cover one epoch"),
    (["OA_LS_WINDOW_DEFAULT_S=11", "OA_LS_WINDOW_MAX_S=10"], "OA_LS_WINDOW_DEFAULT_S must be 1..OA_LS_WINDOW_MAX_S"),
    (["OA_LS_SPAN_MAX_TICKS=2000"], "OA_LS_SPAN_MAX_TICKS above 1023"),
    (["OA_LS_WINDOW_MAX_S=200"], "OA_LS_WINDOW_MAX_S at OA_SAMPLE_RATE_HZ is longer than one solve's span"),
    (["OA_SENTENCE_RATE_HZ=20"], "OA_SENTENCE_RATE_HZ must be 1..OA_SAMPLE_RATE_HZ"),
    (["OA_SENTENCE_DISTANCE_DECIMALS=4"], "OA_SENTENCE_DISTANCE_DECIMALS must be 1..3"),
    (["OA_CAN_BASE_ID=0x7FE"], "OA_CAN_BASE_ID .. OA_CAN_BASE_ID + 4"),
    (["OA_CAN_J1939_SOURCE_ADDRESS=254"], "OA_CAN_J1939_SOURCE_ADDRESS must be 0..253"),
    (["OA_CAN_J1939_PRIORITY=8"], "OA_CAN_J1939_PRIORITY must be 0..7"),
    (["OA_CAN_CRC8_TABLE_BYTES=16"], "OA_CAN_CRC8_TABLE_BYTES must be 32 or 256"),
    (["OA_APP_OUT_BUF_SIZE=64"], "OA_APP_OUT_BUF_SIZE must hold OA_RECORD_LINE_MAX"),
    (["OA_VKF_GRADE_DECAY_DS=0"], "OA_VKF_GRADE_DECAY_DS must be at least 1"),
]


def main():
    src = os.path.abspath(sys.argv[1])
    cc = sys.argv[2] if len(sys.argv) > 2 else "cc"
    board = os.path.join(src, "hal", "stm32f2", "oa_board_options.h")
    good = [("host defaults", []),
            ("STM32 board options", ['OA_OPTIONS_FILE="%s"' % board]),
            ("STM32 board, vehicle filter out", ['OA_OPTIONS_FILE="%s"' % board, "OA_WITH_VKF=0"]),
            ("the 256-entry CAN CRC table", ["OA_CAN_CRC8_TABLE_BYTES=256"])]
    failures = 0
    with tempfile.TemporaryDirectory() as tmp:
        tu = os.path.join(tmp, "options.c")
        with open(tu, "w") as f:
            f.write('#include "oa_app.h"\nint oa_options_check_unit(void);\nint oa_options_check_unit(void) { return 0; }\n')

        def compile_with(defines):
            cmd = [cc, "-std=c11", "-fsyntax-only", "-I" + os.path.join(src, "firmware"),
                   "-I" + os.path.join(src, "drivers")] + ["-D" + d for d in defines] + [tu]
            return subprocess.run(cmd, capture_output=True, text=True)

        for name, defines in good:
            r = compile_with(defines)
            ok = r.returncode == 0
            failures += not ok
            print("%s: %s compiles%s" % ("ok" if ok else "FAIL", name, "" if ok else ":\n" + r.stderr[-2000:]))
        for defines, expect in BAD:
            r = compile_with(defines)
            ok = r.returncode != 0 and expect in r.stderr
            failures += not ok
            what = " ".join("-D" + d for d in defines)
            if ok:
                print("ok: %s refused: %s" % (what, expect))
            else:
                print("FAIL: %s: rc %d, expected an error with %r; stderr:\n%s" %
                      (what, r.returncode, expect, r.stderr[-2000:]))
    print("options_checks: %d good, %d bad settings, %d failures" % (len(good), len(BAD), failures))
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main())

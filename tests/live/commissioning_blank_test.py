#!/usr/bin/env python3
"""A unit fresh from the factory commissioned through compass-live (issue:
a new unit locks up after its first calibration).

    commissioning_blank_test.py COMPASS_LIVE tests/data/commissioning_blank.csv
    commissioning_blank_test.py COMPASS_LIVE tests/data/commissioning_kit.csv \
        --rx tests/data/commissioning_kit.rx.csv --swing-end 101.5

A blank EEPROM file stands for the part as it leaves the factory. Through
compass-live's pseudo-terminal, in real time: UNLOCK, CAL,START, the
stream's swing (commissioning_blank: 388 degrees, 48 s at 8 deg/s),
CAL,FINISH, ARM, PEND, SAVE. With --rx (the simulator kit: a 400-degree
swing at 4 deg/s and 5 kn, and the GNSS's RMC every second on the receive
line) the finish must also answer DEV,OK with 18 sectors, and ALIGN and the
card come back after the power cycle.
Every command must be answered within kAnswerS, and while the settings
are unsaved no alarm's ALR may go out more than once a second. A second
run on the same EEPROM file (a power cycle) must have every setting back.
Stdlib only.
"""
import argparse
import os
import re
import sys
import tempfile
import time

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from compass_live_test import Live, expect  # noqa: E402

ANSWER_S = 3.0           # a command's answer (README: within 2 s of its arrival at 4800 baud)
SWING_END_S = 50.5       # the stream turns 8 deg/s for 48 s, then holds
SETTINGS = [("ARM,X", "12.0"), ("ARM,Z", "8.0"), ("PEND,FN", "1.20"), ("PEND,ZETA", "0.50")]


def alr_per_second(text, window_s):
    """The most ALR sentences of any one alarm in `text`, per second of it."""
    counts = {}
    for m in re.finditer(r"\$HCALR,[^,]*,(\d+),", text):
        counts[m.group(1)] = counts.get(m.group(1), 0) + 1
    return max(counts.values(), default=0) / window_s, counts


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("binary")
    ap.add_argument("stream")
    ap.add_argument("--rx", help="the receive line's script (the kit's RMC)")
    ap.add_argument("--swing-end", type=float, default=SWING_END_S, help="s after the start to send FINISH")
    args = ap.parse_args()
    binary, stream = args.binary, args.stream
    extra = ("--rx", args.rx) if args.rx else ()
    with tempfile.TemporaryDirectory() as d:
        eeprom = os.path.join(d, "eeprom.bin")  # absent: compass-live starts from an erased part
        live = Live(binary, stream, eeprom, seconds=0, extra=extra)
        t0 = time.time()
        try:
            expect(live.ask("PKMZC,UNLOCK", "PKMZC,CAL,START", timeout=ANSWER_S), ["OK,UNLOCK", "OK,CAL"],
                   "UNLOCK and CAL,START on a blank unit")
            live.drain(args.swing_end - (time.time() - t0))
            finish = live.ask("PKMZC,CAL,FINISH", timeout=ANSWER_S)
            if not finish or not finish[0].startswith("CAL,OK,18,"):
                raise SystemExit(f"FAIL: CAL,FINISH answered {finish}")
            print(f"ok: the swing's finish: {finish[0]}")
            if args.rx:
                dev = live.answers(1, timeout=ANSWER_S)
                if not dev or not dev[0].startswith("DEV,OK,"):
                    raise SystemExit(f"FAIL: the GNSS swing's deviation answered {dev}")
                print(f"ok: the GNSS-referenced deviation: {dev[0]}")
            # The flood the issue saw: ALR at every cycle, no answer again.
            text = live.drain(3.0)
            rate, counts = alr_per_second(text, 3.0)
            if rate > 1.0 + 1e-9 + 1 / 3.0:  # at most once a second, and one at the window's edge
                raise SystemExit(f"FAIL: ALR {counts} in 3 s after the finish: more than once a second")
            print(f"ok: after the finish, ALR by alarm in 3 s: {counts or 'none'}")
            for name, value in SETTINGS:
                expect(live.ask(f"PKMZC,SET,{name},{value}", timeout=ANSWER_S), [f"OK,{name.split(',')[0]}"],
                       f"SET,{name} answered within {ANSWER_S} s")
            expect(live.ask("PKMZC,SAVE", timeout=ANSWER_S), ["OK,SAVE"], "SAVE")
            time.sleep(1.0)
            expect(live.ask("PKMZC,GET,CAL", timeout=ANSWER_S), ["CAL,CALIBRATED"], "calibrated before the restart")
            calibration = live.ask("PKMZC,GET,CALDATA", timeout=ANSWER_S)
            card_gets = ["PKMZC,GET,ALIGN"] + [f"PKMZC,GET,DEV,{i}" for i in range(0, 36, 9)]
            card = live.ask(*card_gets, timeout=ANSWER_S) if args.rx else []
        finally:
            live.close()
        live = Live(binary, stream, eeprom, extra=extra)  # a power cycle: the EEPROM file kept
        try:
            gets = [f"PKMZC,GET,{n}" for n, _ in SETTINGS] + ["PKMZC,GET,CAL", "PKMZC,GET,CALDATA"]
            want = [f"{n},{v}" for n, v in SETTINGS] + ["CAL,CALIBRATED"] + calibration
            if args.rx:
                gets += card_gets
                want += card
            expect(live.ask(*gets, timeout=ANSWER_S), want, "every setting back after a power cycle")
        finally:
            live.close()
    return 0


if __name__ == "__main__":
    sys.exit(main())

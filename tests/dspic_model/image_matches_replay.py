#!/usr/bin/env python3
"""The firmware image on the instruction model against compass-replay.

    image_matches_replay.py --dspic-run BIN --compass-replay BIN --images DIR [--case NAME ...]
    image_matches_replay.py ... --faults

Each case runs tools/dspic-run on the image that dspic_flash_xc16.py links
(Free, and PRO where the case says) and compass-replay on the firmware
compiled for the host, with the same stream, settings and receive line,
and holds their UART output together, byte for byte.

compass-replay's model charges a register access 8 cycles and an
instruction nothing: its cycle computes in no time and queues its
sentences at its slot; the part's computes for about 3.4 ms (54,000
cycles) before it queues them. The firmware's output does not depend on
that: a finish takes one step between two cycles, a save three words, and
REBOOT resets on a slot of the grid once its answer has gone. Before the
last two (docs/dspic_model.md), seaway_swing_save_reboot differed: SAVE's
answer a sentence later, and after REBOOT every pendulum sum.

--faults: the handlers' real faults on the Free image (dspic-run --fault):
a misaligned access, the stack past SPLIM, a division by zero, Timer1
stopped; each must be followed by the watchdog's reset and the next start's
TXT (RESET TRAP ADDRESS, STACK, MATH, RESET WDT).

--images DIR holds free.elf and pro.elf; missing, they are linked there
(dspic_flash_xc16.py --elf). Exit 77 without the toolchain unless
COMPASS_REQUIRE_XC16 is set.
"""
import argparse
import collections
import os
import re
import subprocess
import sys
import tempfile

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
DATA = os.path.join(ROOT, "tests", "data")
SKIP = 77
CAL = "--mode vector --dip 53 --sensor-cal 120,-81,536973,-18667,488436"

# name: (stream, arguments for both, levels, --check-functions)
CASES = {
    "paper_fig6": ("paper_fig6_tilt_0_3", "--mode paper", ("free", "pro"), False),
    "vector_installed": ("vector_seaway_short", CAL + " --rx vector_seaway_installed.rx.csv", ("free", "pro"),
                         True),
    "vector_installed_raw_38400": ("vector_seaway_short",
                                   CAL + " --baud 38400 --rx vector_seaway_installed_raw.rx.csv", ("free",),
                                   False),
    "gnss_swing": ("commissioning_kit", CAL + " --rx commissioning_kit_swing.rx.csv", ("free",), False),
    "commissioning_blank": ("commissioning_blank", "--rx commissioning_blank.rx.csv", ("free", "pro"), False),
    # A blank unit's GNSS swing, through the finish's deviation table
    # (the pass that made the next cycle 9.4 ms late and NOT CALIBRATED's
    # clearing 0.01 s later, before apply_deviation's CORDICs were halved).
    "gnss_swing_blank": ("commissioning_kit", "--rx commissioning_kit_swing.rx.csv", ("free",), False),
    # The seaway's swing, CAL,START and FINISH, SAVE, REBOOT (the save's
    # words a fixed count a cycle, the reset on its slot: docstring).
    "seaway_swing_save_reboot": ("vector_seaway_short", "--mode vector --dip 53 --rx vector_seaway_swing.rx.csv",
                                 ("free", "pro"), False),
}

FAULTS = {
    "address": "RESET TRAP ADDRESS",
    "stack": "RESET TRAP STACK",
    "math": "RESET TRAP MATH",
    "timer1": "RESET WDT",
}


def words(args):
    """The arguments, an --rx file named as it lies in tests/data."""
    out = args.split()
    for i, a in enumerate(out):
        if a == "--rx":
            out[i + 1] = os.path.join(DATA, out[i + 1])
    return out


def lines(text):
    return [l for l in text.replace("\r", "").split("\n") if l]


def compare(image, host):
    """None when they agree byte for byte, else where they part."""
    if image == host:
        return None
    a, b = lines(image), lines(host)
    n = next((i for i in range(min(len(a), len(b))) if a[i] != b[i]), min(len(a), len(b)))
    return (f"differ at line {n + 1}: image {a[n] if n < len(a) else '(ended)'!r}, "
            f"compass-replay {b[n] if n < len(b) else '(ended)'!r}")


def image_of(images, level):
    path = os.path.join(images, f"{level}.elf")
    if not os.path.exists(path):
        r = subprocess.run([sys.executable, os.path.join(ROOT, "tools", "bench", "dspic_flash_xc16.py"), "-O", level,
                            "--elf", path, "--work", os.path.join(images, f"work-{level}")],
                           capture_output=True, text=True)
        if r.returncode == SKIP:
            print(f"image_matches_replay: {r.stderr.strip()}")
            sys.exit(1 if os.environ.get("COMPASS_REQUIRE_XC16") else SKIP)
        if r.returncode:
            raise SystemExit(f"image_matches_replay: linking the {level} image failed:\n{r.stdout[-2000:]}{r.stderr[-2000:]}")
    return path


def run_case(args, name):
    stream, arguments, levels, check = CASES[name]
    csv = os.path.join(DATA, f"{stream}.csv")
    host = subprocess.run([args.compass_replay, *words(arguments), csv], capture_output=True)
    failed = 0
    for level in levels:
        elf = image_of(args.images, level)
        extra = ["--check-functions"] if check and level == "free" else []
        r = subprocess.run([args.dspic_run, "--stats", *extra, *words(arguments), elf, csv], capture_output=True)
        err = r.stderr.decode(errors="replace")
        why = None
        if r.returncode != 0:
            why = f"dspic-run exited {r.returncode}: {err.strip()[-1500:]}"
        else:
            why = compare(r.stdout.decode("latin-1"), host.stdout.decode("latin-1"))
        speed = re.search(r"\(([\d.]+)x the part's real time\), ([\d.]+) M by CPU time \(([\d.]+)x\)", err)
        ok = why is None
        failed += not ok
        print(f"{'ok  ' if ok else 'FAIL'} {name} ({level}): {len(r.stdout):,} bytes"
              + (f", {speed.group(3)}x real time by CPU time" if speed else "") + (f": {why}" if why else ""))
    return failed


def run_faults(args):
    elf = image_of(args.images, "free")
    csv = os.path.join(args.work, "seaway_8s.csv")
    with open(os.path.join(DATA, "vector_seaway_short.csv")) as f, open(csv, "w") as out:
        out.writelines(l for i, l in enumerate(f) if i <= 400)  # 8 s: the fault at 2 s, the watchdog's 0.5 s, a start
    failed = 0
    for kind, want in FAULTS.items():
        r = subprocess.run([args.dspic_run, "--fault", f"{kind}@2000", *words(CAL), elf, csv], capture_output=True)
        out, err = r.stdout.decode("latin-1"), r.stderr.decode(errors="replace")
        # The TXT of the start after the fault (the first start's is POR's, none).
        txts = [l for l in lines(out) if l.startswith("$HCTXT")]
        reset = re.search(r"watchdog time-out at ([\d.]+) ms", err)
        ok = r.returncode == 0 and reset is not None and len(txts) == 1 and want in txts[0]
        failed += not ok
        print(f"{'ok  ' if ok else 'FAIL'} fault {kind}: {txts[0] if txts else 'no TXT'}; "
              + " ".join(l.replace("dspic-run: ", "") for l in err.strip().splitlines() if "fault at" in l or "time-out" in l))
    return failed


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--dspic-run", required=True)
    ap.add_argument("--compass-replay", required=True)
    ap.add_argument("--images", required=True)
    ap.add_argument("--work", default=None)
    ap.add_argument("--case", action="append", choices=sorted(CASES))
    ap.add_argument("--faults", action="store_true")
    args = ap.parse_args()
    os.makedirs(args.images, exist_ok=True)
    args.work = args.work or tempfile.mkdtemp(prefix="image-run-")
    os.makedirs(args.work, exist_ok=True)
    if args.faults:
        return 1 if run_faults(args) else 0
    failed = sum(run_case(args, name) for name in (args.case or CASES))
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main())

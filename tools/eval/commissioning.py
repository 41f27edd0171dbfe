#!/usr/bin/env python3
"""The GNSS-referenced swing against the level-only fit (issue: commissioning).

    commissioning.py [--check] [--replay BIN] [--out DIR]

The scenario (tools/streams/scenarios/gnss_swing.json) is the issue's: a
level swing of 400 deg at 4 deg/s and 2 m/s with RMC at 1 Hz (0.03 m/s of
velocity noise, a 0.4 m/s current, variation 7.5 W), hard iron, a gain
mismatch, a skew and a symmetric soft iron; CAL,START at 0 and CAL,FINISH at
100 s on the receive line; then 12 headings x 7 tilts to +/-20 deg, each held
6 s. A settled point is a sentence more than 2 s into a hold.

It is replayed twice: with the GNSS, and with the RMC taken off the line
(the level-only fit, and VAR,-7.5 set by hand so that HDT exists). Prints the
worst error of HDM's heading (magnetic_deg) and HDT's (true_deg) on the
settled points. --check fails when the GNSS swing's exceeds 0.5 deg.
"""
import argparse
import csv
import json
import os
import subprocess
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(os.path.dirname(HERE))
sys.path.insert(0, os.path.join(ROOT, "tools", "streams"))
import ship_motion  # noqa: E402

SCENARIO = os.path.join(ROOT, "tools", "streams", "scenarios", "gnss_swing.json")
BOUND_DEG, GOAL_DEG = 0.5, 0.3
SETTLE_MS = 2000


def wrap180(d):
    return (d + 540.0) % 360.0 - 180.0


def replay(binary, stream, rx, trace):
    p = subprocess.run([binary, "--mode", "vector", "--dip", "53", "--rx", rx, "--trace", trace, stream],
                       capture_output=True, text=True)
    if p.returncode != 0:
        raise SystemExit(f"compass-replay failed: {p.stderr}")
    return [line for line in p.stdout.splitlines() if line.startswith("$PKMZR")]


def settled_errors(cfg, stream, trace):
    truth = {int(r["t_ms"]): r for r in csv.DictReader(open(stream))}
    swing = cfg["calibration_swing_s"] * 1000
    hold = cfg["grid_hold_s"] * 1000
    mag, true = [], []
    for r in csv.DictReader(open(trace)):
        t = int(r["t_ms"])
        if t < swing or (t - swing) % hold < SETTLE_MS or not r["magnetic_deg"]:
            continue
        row = truth[t - t % cfg["row_ms"]]
        mag.append(abs(wrap180(float(r["magnetic_deg"]) - float(row["true_heading"]))))
        if r["true_deg"]:
            true.append(abs(wrap180(float(r["true_deg"]) - float(row["true_north_heading"]))))
        else:
            true.append(float("inf"))  # HDT null on a settled point: a failure too
    return mag, true


def run(binary, out):
    os.makedirs(out, exist_ok=True)
    cfg = json.load(open(SCENARIO))
    stream = os.path.join(out, "gnss_swing.csv")
    rx_gnss = os.path.join(out, "gnss_swing.rx.csv")
    subprocess.run([sys.executable, os.path.join(ROOT, "tools", "streams", "ship_motion.py"), SCENARIO, stream,
                    "--rx", rx_gnss], check=True)
    # Level only: the same commands, no GNSS, the variation by hand.
    rx_level = os.path.join(out, "gnss_swing.level.rx.csv")
    body = "PKMZC,SET,VAR,-7.5"
    with open(rx_gnss) as f:
        lines = [line for line in f if "RMC" not in line]
    lines.insert(2, f"0,{ship_motion.nmea_sentence(body)}\n")  # after the header and UNLOCK
    with open(rx_level, "w") as g:
        g.writelines(lines)
    results = {}
    for name, rx in (("gnss", rx_gnss), ("level", rx_level)):
        trace = os.path.join(out, f"gnss_swing.{name}.trace.csv")
        replies = replay(binary, stream, rx, trace)
        mag, true = settled_errors(cfg, stream, trace)
        results[name] = {"replies": replies, "magnetic": max(mag), "true": max(true), "points": len(mag)}
    return results


def report(results):
    g, lv = results["gnss"], results["level"]
    return ("| swing | HDM (magnetic) worst | HDT (true) worst | settled points |\n|---|---|---|---|\n"
            f"| GNSS-referenced | {g['magnetic']:.2f}° | {g['true']:.2f}° | {g['points']} |\n"
            f"| level only | {lv['magnetic']:.2f}° | {lv['true']:.2f}° | {lv['points']} |\n\n"
            f"The swing's answers: `{' '.join(r.split('*')[0] for r in g['replies'][-2:])}`. "
            f"Bound {BOUND_DEG}° on every settled point (goal {GOAL_DEG}°).\n")


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--check", action="store_true")
    ap.add_argument("--replay", default=os.environ.get(
        "COMPASS_REPLAY", os.path.join(ROOT, "build", "bench", "bin", "compass-replay")))
    ap.add_argument("--out", default=os.path.join(ROOT, "build", "eval"))
    args = ap.parse_args()
    results = run(args.replay, args.out)
    print(report(results))
    g = results["gnss"]
    ok = g["magnetic"] <= BOUND_DEG and g["true"] <= BOUND_DEG and g["points"] > 0
    if args.check:
        print("ok" if ok else f"FAIL: the GNSS swing leaves {g['magnetic']:.2f} / {g['true']:.2f} deg")
        return 0 if ok else 1
    return 0


if __name__ == "__main__":
    sys.exit(main())

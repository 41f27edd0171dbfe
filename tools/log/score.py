#!/usr/bin/python3
"""score: a replayed voyage against its reference heading, in MSC.116(73)'s terms.

usage: tools/log/score.py STREAM.csv TRACE.csv [--from-s S]

STREAM.csv is log2stream's stream, whose true_heading is a reference
(a gyrocompass's HDT logged beside the unit, made magnetic by the
variation in use); TRACE.csv is compass-replay's --trace on it. Each HDG
row with a magnetic heading and a reference is scored: the error is the
magnetic heading less the reference, and tools/eval/metrics.py gives its
largest magnitude, its RMS about the mean, its mean (an alignment or a
gyro's own error) and the largest part faster than 0.033 Hz (4.3.2.3:
within 0.5 deg). Rows without a reference are not scored.
"""
import argparse
import bisect
import csv
import os
import sys

sys.path.insert(0, os.path.join(os.path.dirname(os.path.dirname(os.path.abspath(__file__))), "eval"))
import metrics  # noqa: E402


def main(argv):
    ap = argparse.ArgumentParser(prog="score", description=__doc__.split("\n\n")[0])
    ap.add_argument("stream")
    ap.add_argument("trace")
    ap.add_argument("--from-s", type=float, default=0.0)
    a = ap.parse_args(argv)
    with open(a.stream) as f:
        rows = [(int(r["t_ms"]), r.get("true_heading", "")) for r in csv.DictReader(f)]
    times = [t for t, _ in rows]
    errs, unscored = [], 0
    with open(a.trace) as f:
        for r in csv.DictReader(f):
            t = int(r["t_ms"])
            if t < a.from_s * 1000 or not r["magnetic_deg"]:
                continue
            i = bisect.bisect_right(times, t) - 1
            truth = rows[i][1] if i >= 0 else ""
            if not truth:
                unscored += 1
                continue
            errs.append((t, metrics.wrap180(float(r["magnetic_deg"]) - float(truth))))
    if not errs:
        print("score: no HDG with a reference heading to score", file=sys.stderr)
        return 2
    st = metrics.stats(errs)
    print(f"{st['n']} headings scored against the reference ({unscored} without one)")
    print(f"error: max |e| {st['max']:.2f} deg, RMS {st['rms']:.2f} deg about the mean {st['mean']:+.2f} deg")
    fast = st["fast"]
    verdict = "n/a (shorter than 30 s)" if fast != fast else ("within 0.5 deg" if fast <= 0.5 else "over 0.5 deg")
    print(f"faster than 0.033 Hz (4.3.2.3): largest {fast:.2f} deg: {verdict}")
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))

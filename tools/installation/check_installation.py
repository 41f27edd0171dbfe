#!/usr/bin/env python3
"""Checks an installation setting (ARM, PEND) against a recording at sea.

    check_installation.py --rx RX.csv --setting ARM,Z --values 6:10:0.5 STREAM.csv
                          [--from-s S] [--dip DEG] [--calibrate-first-ms N]
                          [--sensor-cal O1,O2,G11,G21,G22] [--backup FILE] [--replay BIN] [--margin PCT]

A wrong lever arm or pendulum model leaves an error in the heading at the
roll's and pitch's frequencies, which a ship holding its course does not
have. So, with no reference heading at all, the value that leaves the
heading smoothest is the one the ship has. The recording is replayed
through compass-replay (the firmware's own code path) once for each value,
with the receive line's `SET,<setting>` changed to it (added after an
UNLOCK when the line has none), and each run is scored by the RMS of the
heading's fast residual: the HDG heading less its centred local quadratic
fit over 30 s (Savitzky-Golay), which follows a steady turn and a turn's
start or end better than a moving average does. Nulls break the fit; only
whole windows count.

Prints each value's score, the least (with a parabola through it and its
neighbours), and the value the receive line told. Exits 1 when the told
value scores more than --margin (default 10) per cent above the least,
2 on bad arguments. Best on a straight leg in a seaway of a few minutes.
ARM,X and ARM,Y are not offered: they move the heading far less than
ARM,Z and PEND do, and heave that moves with the pitch (as a ship's does)
pulls their least away from the truth: on the evaluation's voyage it
reads ARM,X 8.4 m for 12 (README, "Checking the installation").
"""
import argparse
import csv
import os
import subprocess
import sys
import tempfile
from concurrent.futures import ThreadPoolExecutor

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
sys.path.insert(0, os.path.join(ROOT, "tools", "streams"))
sys.path.insert(0, os.path.join(ROOT, "tools", "eval"))
from metrics import wrap180  # noqa: E402
from ship_motion import nmea_sentence as sentence  # noqa: E402

WINDOW_S = 30.0


def parse_values(text):
    if ":" in text:
        a, b, step = (float(x) for x in text.split(":"))
        if step <= 0 or b < a:
            raise ValueError("A:B:STEP needs A <= B and STEP > 0")
        n = int(round((b - a) / step))
        return [round(a + k * step, 6) for k in range(n + 1)]
    return [float(x) for x in text.split(",")]


def read_rx(path):
    with open(path) as f:
        rows = f.read().splitlines()
    if not rows or rows[0].strip() != "t_ms,line":
        raise ValueError(f"{path}:1:1: the header must be t_ms,line")
    return [tuple(r.split(",", 1)) for r in rows[1:] if r]


def told_in(rows, setting):
    """The value the receive line's last SET,<setting> gives (text), or None."""
    prefix = f"$PKMZC,SET,{setting},"
    told = None
    for _, line in rows:
        if line.startswith(prefix):
            told = line[len(prefix):line.index("*")] if "*" in line else line[len(prefix):]
    return told


def rx_with(rows, setting, value, decimals):
    """The receive line with SET,<setting> taking value (added after an UNLOCK if absent)."""
    prefix = f"$PKMZC,SET,{setting},"
    line_with = sentence(f"PKMZC,SET,{setting},{value:.{decimals}f}")
    if told_in(rows, setting) is not None:
        return [(t, line_with if line.startswith(prefix) else line) for t, line in rows]
    t0 = rows[0][0] if rows else "0"
    out = list(rows)
    if not any(l.startswith("$PKMZC,UNLOCK") for _, l in rows):
        out.insert(0, (t0, sentence("PKMZC,UNLOCK")))
    # after the UNLOCK, at its time
    at = next(i + 1 for i, (_, l) in enumerate(out) if l.startswith("$PKMZC,UNLOCK"))
    out.insert(at, (out[at - 1][0], line_with))
    return out


def quadratic_fit_weights(m):
    """Savitzky-Golay weights of a centred quadratic fit over 2m+1 evenly spaced samples."""
    den = (2 * m - 1) * (2 * m + 1) * (2 * m + 3)
    return [3.0 * (3 * m * m + 3 * m - 1 - 5 * k * k) / den for k in range(-m, m + 1)]


def fast_residuals(times_s, headings, window_s=WINDOW_S):
    """Each heading less its centred quadratic fit, where a whole window of valid,
    evenly spaced samples surrounds it. headings: degrees or None."""
    if len(times_s) < 3:
        return []
    steps = sorted(b - a for a, b in zip(times_s, times_s[1:]))
    dt = steps[len(steps) // 2]
    m = int(round(window_s / dt / 2))
    w = quadratic_fit_weights(m)
    out, run = [], []

    def close(run):
        # unwrap, then fit every sample with m neighbours each side
        u = [run[0]]
        for h in run[1:]:
            u.append(u[-1] + wrap180(h - u[-1]))
        for i in range(m, len(u) - m):
            fit = sum(wk * u[i - m + k] for k, wk in enumerate(w))
            out.append(u[i] - fit)

    last_t = None
    for t, h in zip(times_s, headings):
        if h is None or (last_t is not None and abs(t - last_t - dt) > dt / 2):
            if run:
                close(run)
            run = []
        if h is not None:
            run.append(h)
        last_t = t
    if run:
        close(run)
    return out


def score(residuals):
    if not residuals:
        return None, None
    rms = (sum(r * r for r in residuals) / len(residuals)) ** 0.5
    return rms, max(abs(r) for r in residuals)


def replay(args, rows, value, decimals, workdir):
    rx_rows = rx_with(rows, args.setting, value, decimals)
    rx = os.path.join(workdir, f"rx_{value}.csv")
    trace = os.path.join(workdir, f"trace_{value}.csv")
    with open(rx, "w") as f:
        f.write("t_ms,line\n" + "".join(f"{t},{l}\n" for t, l in rx_rows))
    # A unit's own settings (compass-tool check-install), else vector mode's defaults.
    cmd = [args.replay] + (["--backup", args.backup] if args.backup else ["--mode", "vector"])
    cmd += ["--trace", trace, "--rx", rx]
    if args.dip is not None:
        cmd += ["--dip", str(args.dip)]
    if args.calibrate_first_ms is not None:
        cmd += ["--calibrate-first-ms", str(args.calibrate_first_ms)]
    if args.sensor_cal:
        cmd += ["--sensor-cal", args.sensor_cal]
    p = subprocess.run(cmd + [args.stream], capture_output=True, text=True)
    if p.returncode not in (0, 3):
        raise SystemExit(f"check_installation: compass-replay failed ({p.returncode}): {p.stderr.strip()}")
    # A value the firmware refuses (out of range, locked) would score the old one.
    name = args.setting.split(",")[0]
    refused = [l for l in p.stdout.splitlines() if l.startswith(f"$PKMZR,ERR,{name},")
               or (l.startswith("$PKMZR,ERR,") and f"SET,{args.setting}" in l)]
    if refused:
        raise ValueError(f"the firmware refused {args.setting} {value:g}: {refused[0]}")
    times, headings = [], []
    with open(trace) as f:
        for row in csv.DictReader(f):
            t = int(row["t_ms"]) / 1000.0
            if t < args.from_s:
                continue
            times.append(t)
            headings.append(float(row["heading_deg"]) if row["heading_deg"] and row["valid"] == "1" else None)
    return score(fast_residuals(times, headings))


def least_by_parabola(values, scores):
    k = min(range(len(values)), key=lambda i: scores[i])
    if 0 < k < len(values) - 1:
        (x0, x1, x2), (y0, y1, y2) = values[k - 1:k + 2], scores[k - 1:k + 2]
        den = (x0 - x1) * (x0 - x2) * (x1 - x2)
        a = (x2 * (y1 - y0) + x1 * (y0 - y2) + x0 * (y2 - y1)) / den
        b = (x2 * x2 * (y0 - y1) + x1 * x1 * (y2 - y0) + x0 * x0 * (y1 - y2)) / den
        if a > 0:
            return k, -b / (2 * a)
    return k, values[k]


def main(argv):
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("stream")
    ap.add_argument("--rx", required=True, help="the receive line as told at installation (t_ms,line)")
    ap.add_argument("--setting", required=True, choices=["ARM,Z", "PEND,FN", "PEND,ZETA"])
    ap.add_argument("--values", required=True, help="A:B:STEP or v1,v2,...")
    ap.add_argument("--from-s", type=float, default=0.0, help="score from this time (s), after any swing")
    ap.add_argument("--dip", type=float)
    ap.add_argument("--calibrate-first-ms", type=int)
    ap.add_argument("--sensor-cal")
    ap.add_argument("--backup", help="boot the replays from this settings backup (compass-tool backup)")
    ap.add_argument("--margin", type=float, default=10.0, help="per cent above the least that still passes")
    ap.add_argument("--replay", default=os.environ.get("COMPASS_REPLAY",
                                                      os.path.join(ROOT, "build", "host", "bin", "compass-replay")))
    args = ap.parse_args(argv)
    try:
        values = parse_values(args.values)
        rows = read_rx(args.rx)
    except (ValueError, OSError) as e:
        print(f"check_installation: {e}", file=sys.stderr)
        return 2
    if len(values) < 2:
        print("check_installation: --values needs two values or more", file=sys.stderr)
        return 2
    decimals = 2 if args.setting.startswith("PEND") else 1
    told = told_in(rows, args.setting)
    try:
        told_value = float(told) if told not in (None, "") else None
    except ValueError:
        print(f"check_installation: the receive line's SET,{args.setting} value '{told}' is not a number",
              file=sys.stderr)
        return 2
    if told_value is not None and told_value not in values:
        values = sorted(values + [told_value])
    done = []

    def one(v):
        r = replay(args, rows, v, decimals, d)
        done.append(v)
        print(f"check_installation: {len(done)} of {len(values)} replays done ({args.setting} {v:g})",
              file=sys.stderr, flush=True)
        return r

    with tempfile.TemporaryDirectory() as d, ThreadPoolExecutor(os.cpu_count() or 2) as ex:
        try:
            results = list(ex.map(one, values))
        except ValueError as e:
            print(f"check_installation: {e}", file=sys.stderr)
            return 2
    if any(r[0] is None for r in results):
        print("check_installation: no whole 30 s window of valid headings after --from-s", file=sys.stderr)
        return 2
    print(f"{args.setting}: RMS and max of the heading's fast residual (less its centred {WINDOW_S:.0f} s "
          f"quadratic fit), from t = {args.from_s:g} s, degrees")
    for v, (rms, mx) in zip(values, results):
        mark = "  <- told" if v == told_value else ""
        print(f"  {v:8.2f}  {rms:.3f}  {mx:.3f}{mark}")
    scores = [r[0] for r in results]
    k, best = least_by_parabola(values, scores)
    edge = " (at the edge of the range: widen it)" if k in (0, len(values) - 1) else ""
    print(f"least: {values[k]:g} (parabola {best:.2f}){edge}")
    if told_value is None:
        print("told: none on the receive line (the default stands)")
        return 0
    over = 100.0 * (scores[values.index(told_value)] / scores[k] - 1.0)
    verdict = "OK" if over <= args.margin else "CHECK"
    print(f"told: {told_value:g}, {over:.0f} % above the least: {verdict}")
    return 0 if verdict == "OK" else 1


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))

#!/usr/bin/env python3
"""Reads the pendulum's natural frequency and damping from a release test.

    pendulum_decay.py LOG [--period-ms P] [--axis pitch|roll|auto]

The technician holds the unit level and still, holds the pendulum about 10
degrees off about one axis, starts logging the unit's XDR (SET,SENT,XDR at
20 ms, 38400 baud), lets the pendulum go, and logs a few seconds more. The
pendulum rings down as a second-order system released from rest:

    x(t) = c + D                                        t <= t_r
    x(t) = c + D exp(-s u) (cos(wd u) + (s / wd) sin(wd u)),  u = t - t_r

s = zeta wn, wd = wn sqrt(1 - zeta^2). The five parameters (c, D, s, wd,
t_r) are fitted to the log by least squares (Levenberg-Marquardt), and
FN = wn / 2 pi, ZETA = s / wn follow, with the SET commands that tell the
unit them.

LOG holds either the unit's sentences one a line (any others, and lines
with a bad checksum, are skipped; an XDR with a bad checksum still takes
its place in time) with --period-ms the XDR period, or rows t_ms,line from
a logger that stamps each line. XDR is the compensated tilt: with no ARM
set and no speed known, as at a bench, it is the pendulum's reading.

Exits 0 with the values, 1 when the log cannot give them (it says why:
no deflection at the start, no overshoot above the noise, a decay that is
not second-order, too few samples a period, a value outside the unit's
range), 2 on bad arguments or an unreadable log. Stdlib only.
"""
import argparse
import math
import os
import re
import statistics
import sys

ROOT = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
sys.path.insert(0, os.path.join(ROOT, "tools", "streams"))
from ship_motion import nmea_checksum, nmea_sentence  # noqa: E402

# The unit's ranges (SET,PEND: README "Settings").
FN_RANGE_HZ = (0.20, 5.00)
ZETA_RANGE = (0.05, 2.00)
MIN_DEFLECTION_DEG = 2.0
MIN_SAMPLES_PER_PERIOD = 4.0
FIT_SPAN_S = 6.0  # of the decay after the release: ZETA 0.05 at 0.2 Hz is still ringing, the rest is long settled


class Refused(Exception):
    """The log cannot give FN and ZETA; the message says why."""


# ------------------------------------------------------------------ the log

def checksum_ok(sentence):
    m = re.fullmatch(r"\$([^*]*)\*([0-9A-Fa-f]{2})", sentence)
    return bool(m) and nmea_checksum(m.group(1)) == int(m.group(2), 16)


def xdr_angles(sentence):
    """{'PTCH': deg or None, 'ROLL': deg or None} of an XDR sentence."""
    fields = sentence[1:sentence.index("*")].split(",")[1:]
    out = {}
    for k in range(0, len(fields) - 3, 4):
        kind, value, unit, name = fields[k:k + 4]
        if kind == "A" and unit in ("D", "") and name in ("PTCH", "ROLL"):
            out[name] = float(value) if value else None
    return out


def read_log(lines, period_ms):
    """[(t_s, {'PTCH':..., 'ROLL':...} or None)], one per XDR slot."""
    stamped = any(re.fullmatch(r"\d+,\$.*", ln.strip()) for ln in lines)
    bare = any(ln.strip().startswith("$") for ln in lines)
    if stamped and bare:
        raise ValueError("the log mixes stamped rows (t_ms,line) with bare sentences")
    samples = []
    k = 0
    for ln in lines:
        ln = ln.strip()
        m = re.fullmatch(r"(\d+),(\$.*)", ln)
        if m:
            t, sentence = int(m.group(1)) / 1000.0, m.group(2)
        elif ln.startswith("t_ms,") or "$" not in ln:
            continue
        else:
            if period_ms is None:
                raise ValueError("bare lines carry no time: give --period-ms (the XDR period)")
            sentence, t = ln[ln.index("$"):], None
        if sentence[3:6] != "XDR":
            continue
        if t is None:
            t = k * period_ms / 1000.0
        k += 1
        samples.append((t, xdr_angles(sentence) if checksum_ok(sentence) else None))
    return samples


# ------------------------------------------------------------------ the model

def free_decay(p, t):
    c, d, s, wd, tr = p
    u = t - tr
    if u <= 0:
        return c + d
    return c + d * math.exp(-s * u) * (math.cos(wd * u) + s / wd * math.sin(wd * u))


def solve(a, b):
    """a x = b by Gaussian elimination with partial pivoting (a small and dense)."""
    n = len(b)
    m = [row[:] + [b[i]] for i, row in enumerate(a)]
    for i in range(n):
        piv = max(range(i, n), key=lambda r: abs(m[r][i]))
        if abs(m[piv][i]) < 1e-300:
            raise ZeroDivisionError
        m[i], m[piv] = m[piv], m[i]
        for r in range(i + 1, n):
            f = m[r][i] / m[i][i]
            for c in range(i, n + 1):
                m[r][c] -= f * m[i][c]
    x = [0.0] * n
    for i in reversed(range(n)):
        x[i] = (m[i][n] - sum(m[i][c] * x[c] for c in range(i + 1, n))) / m[i][i]
    return x


def fit(ts, xs, p0):
    """Levenberg-Marquardt on free_decay: the parameters and the RMS residual."""
    def cost(p):
        return sum((free_decay(p, t) - x) ** 2 for t, x in zip(ts, xs))

    p, lam = list(p0), 1e-3
    e = cost(p)
    for _ in range(200):
        steps = [max(1e-7, 1e-6 * abs(v)) for v in p]
        jac = []
        for t in ts:
            row = []
            for j in range(5):
                hi, lo = p[:], p[:]
                hi[j] += steps[j]
                lo[j] -= steps[j]
                row.append((free_decay(hi, t) - free_decay(lo, t)) / (2 * steps[j]))
            jac.append(row)
        r = [x - free_decay(p, t) for t, x in zip(ts, xs)]
        jtj = [[sum(jr[i] * jr[j] for jr in jac) for j in range(5)] for i in range(5)]
        jtr = [sum(jr[i] * ri for jr, ri in zip(jac, r)) for i in range(5)]
        improved = False
        while lam < 1e12:
            a = [[jtj[i][j] * (1 + lam if i == j else 1) for j in range(5)] for i in range(5)]
            try:
                dp = solve(a, jtr)
            except ZeroDivisionError:
                lam *= 10
                continue
            q = [v + dv for v, dv in zip(p, dp)]
            q[2] = max(q[2], 1e-6)  # a decay, and a ringing: s and wd stay positive
            q[3] = max(q[3], 1e-3)
            eq = cost(q)
            if eq < e:
                done = e - eq < 1e-12 * max(e, 1e-30)
                p, e, lam, improved = q, eq, max(lam / 10, 1e-9), True
                break
            lam *= 10
        if not improved or done:
            break
    return p, math.sqrt(e / len(ts))


# ------------------------------------------------------------------ the reading

def read_decay(samples, axis="auto"):
    """The fit on one axis of the XDR samples: a dict of what was found."""
    series = {}
    for name in ("PTCH", "ROLL"):
        pts = [(t, a[name]) for t, a in samples if a is not None and a.get(name) is not None]
        if pts:
            series[name] = pts
    if not series:
        raise Refused("no XDR pitch or roll in the log (SET,SENT,XDR,20 at 38400 baud)")
    if axis == "auto":
        def spread(pts):
            v = [x for _, x in pts]
            return max(v) - min(v)
        name = max(series, key=lambda n: spread(series[n]))
    else:
        name = {"pitch": "PTCH", "roll": "ROLL"}[axis]
        if name not in series:
            raise Refused(f"no XDR {axis} in the log")
    pts = series[name]
    if len(pts) < 20:
        raise Refused(f"only {len(pts)} samples of {name}: log the release and a few seconds after it")
    ts, xs = [t for t, _ in pts], [x for _, x in pts]
    dt = statistics.median(b - a for a, b in zip(ts, ts[1:]))
    quarter = max(5, len(xs) // 4)
    settled = xs[-quarter:]
    c0, held = statistics.median(settled), statistics.median(xs[:5])
    d0 = held - c0
    if abs(d0) < MIN_DEFLECTION_DEG:
        raise Refused(f"the log starts {abs(d0):.1f} deg from where the pendulum settles: start logging "
                      f"with it held about 10 deg off, then let it go")
    # The noise: the pot's, where the pendulum is still (held, or settled),
    # and at least XDR's 0.1 deg steps.
    noise = max(statistics.pstdev(settled), 0.1 / math.sqrt(12))
    moved = max(0.2, 0.05 * abs(d0), 4 * noise)
    i_rel = next((i for i, x in enumerate(xs) if abs(x - held) > moved), None)
    if i_rel is None or i_rel == 0:
        raise Refused("no release seen: the log must start while the pendulum is held")
    if i_rel >= 5:
        noise = max(min(noise, statistics.pstdev(xs[:i_rel])), 0.1 / math.sqrt(12))
    # The first overshoot, past the settled value: its time from the
    # release is half a damped period, its size D exp(-s pi / wd).
    t_rel = ts[i_rel - 1]
    after = [(t, x - c0) for t, x in zip(ts[i_rel:], xs[i_rel:])]
    crossed = [k for k, (_, e) in enumerate(after) if e * d0 < 0]
    overshoot, t_peak = 0.0, None
    if crossed:
        k = crossed[0]
        while k + 1 < len(after) and after[k + 1][1] * d0 < 0 and abs(after[k + 1][1]) >= abs(after[k][1]):
            k += 1
        overshoot, t_peak = abs(after[k][1]), after[k][0]
    needed = max(3 * noise, 0.15)
    if overshoot < needed:
        r = needed / abs(d0)
        zeta_above = -math.log(r) / math.sqrt(math.pi ** 2 + math.log(r) ** 2)
        raise Refused(f"no overshoot above the noise ({overshoot:.2f} deg, {needed:.2f} needed): the "
                      f"pendulum is damped near or over critical, ZETA above about {zeta_above:.2f}, "
                      f"and a release cannot tell FN")
    wd0 = math.pi / max(t_peak - t_rel, dt)
    s0 = max(-math.log(min(overshoot / abs(d0), 0.99)) * wd0 / math.pi, 1e-3)
    keep = [k for k, t in enumerate(ts) if i_rel - 5 <= k and t <= t_rel + FIT_SPAN_S]
    p, rms = fit([ts[k] for k in keep], [xs[k] for k in keep], [c0, d0, s0, wd0, t_rel])
    c, d, s, wd, tr = p
    wn = math.hypot(wd, s)
    out = {"axis": name, "fn_hz": wn / (2 * math.pi), "zeta": s / wn, "rms_deg": rms, "noise_deg": noise,
           "deflection_deg": d, "settled_deg": c, "release_s": tr, "overshoot_deg": overshoot,
           "period_s": dt, "samples": len(keep), "damped_period_s": 2 * math.pi / wd}
    if out["damped_period_s"] / dt < MIN_SAMPLES_PER_PERIOD:
        raise Refused(f"{out['damped_period_s'] / dt:.1f} samples a period ({dt * 1000:.0f} ms apart, "
                      f"period {out['damped_period_s']:.2f} s): log faster (SET,SENT,XDR,20 at 38400 baud)")
    if rms > max(3 * noise, 0.1):
        raise Refused(f"the decay is not a second-order ringing: the fit leaves {rms:.2f} deg RMS against "
                      f"{noise:.2f} deg of noise (was the unit moved, or the pendulum touched?)")
    # The unit takes both in hundredths: the range is the rounded value's.
    if not FN_RANGE_HZ[0] <= round(out["fn_hz"], 2) <= FN_RANGE_HZ[1]:
        raise Refused(f"FN {out['fn_hz']:.2f} Hz is outside the unit's {FN_RANGE_HZ[0]:.2f}-{FN_RANGE_HZ[1]:.2f}")
    if not ZETA_RANGE[0] <= round(out["zeta"], 2) <= ZETA_RANGE[1]:
        raise Refused(f"ZETA {out['zeta']:.2f} is outside the unit's {ZETA_RANGE[0]:.2f}-{ZETA_RANGE[1]:.2f}")
    return out


def set_commands(r):
    bodies = [f"PKMZC,SET,PEND,FN,{r['fn_hz']:.2f}", f"PKMZC,SET,PEND,ZETA,{r['zeta']:.2f}"]
    return [nmea_sentence(b) for b in bodies]


def main(argv):
    ap = argparse.ArgumentParser(description="The pendulum's FN and ZETA from a release test's XDR log.")
    ap.add_argument("log")
    ap.add_argument("--period-ms", type=float, help="the XDR period, for a log of bare sentences")
    ap.add_argument("--axis", choices=("auto", "pitch", "roll"), default="auto")
    try:
        a = ap.parse_args(argv)
    except SystemExit as e:
        return 2 if e.code else 0
    if a.period_ms is not None and not 1 <= a.period_ms <= 10000:
        print("pendulum_decay: --period-ms takes 1..10000", file=sys.stderr)
        return 2
    try:
        with open(a.log, errors="replace") as f:
            samples = read_log(f.read().splitlines(), a.period_ms)
    except (OSError, ValueError) as e:
        print(f"pendulum_decay: {a.log}: {e}", file=sys.stderr)
        return 2
    try:
        r = read_decay(samples, a.axis)
    except Refused as e:
        print(f"pendulum_decay: refused: {e}", file=sys.stderr)
        return 1
    axis = {"PTCH": "pitch", "ROLL": "roll"}[r["axis"]]
    print(f"{axis}: released at {r['release_s']:.2f} s from {r['deflection_deg']:+.1f} deg off "
          f"{r['settled_deg']:.1f}; {r['samples']} samples {r['period_s'] * 1000:.0f} ms apart")
    print(f"FN {r['fn_hz']:.2f} Hz, ZETA {r['zeta']:.2f} (damped period {r['damped_period_s']:.2f} s, "
          f"first overshoot {r['overshoot_deg']:.1f} deg, fit RMS {r['rms_deg']:.2f} deg)")
    for line in set_commands(r):
        print(line)
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))

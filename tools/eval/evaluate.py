#!/usr/bin/env python3
"""Runs the scenario suites through compass-replay and reports every figure
in the categories of IMO MSC.116(73).

    tools/eval/run.sh              (builds, then runs this; rewrites README's tables and plots)
    evaluate.py --check            (CI: the same figures; fails only on what must hold)

Two suites:
- Bench (tools/streams/scenarios/*.json): static, follow-up and the paper's
  figures, in raw, paper and vector modes, against two baselines computed
  here in double precision from the same physics: an accelerometer (the
  direction of g - a, with 0.02 g of vibration, the same tilt compensation
  and tracker) and a rate gyro (bias 0.05 deg/s, noise 0.05 deg/s a sample)
  started on the true heading.
- Sea (sea_suite.py): the real pendulum, its lag, the turn and the lever
  arm, varied one factor at a time, each with and without compensation.

Errors are each sentence's heading less the true heading. For the sea:
max |error| with the mean (the alignment) removed, RMS about the mean, and
the fast component, the error less its centred 30 s moving average
(4.3.2.3: above 0.5 deg it must be slower than 0.033 Hz).

What must hold, and fails --check: MSC.116's static and follow-up limits on
vector mode, and the bench targets the project already met (static grid
0.3 deg, seaway 0.5 deg, follow-up 0.5 deg, calibration 0.2 deg). The sea
targets are reported, met or not, with their figures.
"""
import csv
import json
import math
import os
import random
import subprocess
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(os.path.dirname(HERE))
sys.path.insert(0, os.path.join(ROOT, "tools", "streams"))
sys.path.insert(0, HERE)
sys.path.insert(0, os.path.dirname(HERE))
import commissioning  # noqa: E402
import metrics  # noqa: E402
import readme_blocks  # noqa: E402
import sea_suite  # noqa: E402
import ship_motion  # noqa: E402

REPLAY = os.environ.get("COMPASS_REPLAY", os.path.join(ROOT, "build", "bench", "bin", "compass-replay"))
OUT = os.environ.get("COMPASS_EVAL_DIR", os.path.join(ROOT, "build", "eval"))
IMG = os.path.join(ROOT, "docs", "img")
MODES = ["raw", "paper", "vector"]
BASELINES = ["accel", "gyro"]

# Bench scenario: (category, limit_deg, window start after the swing in s, what it shows)
BENCH = {
    "static_level": ("static", 1.0, 5.0, "level, 222.1 deg, sensor and pot noise"),
    "static_grid": ("static", 1.0, None, "12 headings x 13 tilts to +/-20 deg, ideal pendulum"),
    "seaway_turn": ("dynamic", 1.5, 5.0, "roll 15 deg / 10 s, pitch 5 deg / 7 s, turning 3 deg/s, ideal pendulum"),
    "seaway_turn_dynamic": ("dynamic", 1.5, 5.0, "the same with the pendulum's dynamics and accelerations, "
                                                 "no installation told"),
    "follow_up_10": ("follow-up <= 10 deg/s", 0.5, 8.0, "level turn at 10 deg/s"),
    "follow_up_20": ("follow-up 10-20 deg/s", 1.5, 8.0, "level turn at 20 deg/s"),
    "fig10_tilt": ("static", 1.0, 5.0, "222.1 deg, pitched 0 -> 5 -> 0 deg (Fig. 10)"),
}
# Bench targets the project met before the sea work (issue 4), held since.
BENCH_TARGETS = [
    ("vector, ideal pendulum, 12 headings, tilt to +/-20 deg", "static_grid", "vector", 0.3),
    ("vector, seaway +/-15 roll / +/-5 pitch, turning 3 deg/s", "seaway_turn", "vector", 0.5),
    ("vector, follow-up at 20 deg/s", "follow_up_20", "vector", 0.5),
    ("vector, follow-up at 10 deg/s", "follow_up_10", "vector", 0.5),
]
CALIBRATION_LEVEL_DEG = 0.2


def load_rows(path):
    with open(path) as f:
        return list(csv.DictReader(f))


def generate(cfg, stream, rx=None):
    path = stream[:-4] + ".json"
    with open(path, "w") as f:
        json.dump(cfg, f, indent=1)
    cmd = [sys.executable, os.path.join(ROOT, "tools", "streams", "ship_motion.py"), path, stream]
    subprocess.run(cmd + (["--rx", rx] if rx else []), check=True)


def write_rx(path, commands):
    with open(path, "w") as f:
        f.write("t_ms,line\n")
        for t, body in commands:
            f.write(f"{t},{ship_motion.nmea_sentence(body)}\n")


def run_replay(stream, mode, cfg, trace, rx=None):
    """compass-replay on a stream as the evaluation runs it: the finished process."""
    cmd = [REPLAY, "--mode", mode, "--trace", trace]
    if mode == "vector":
        cmd += ["--dip", str(cfg["dip_deg"]), "--calibrate-first-ms", str(int(cfg["calibration_swing_s"] * 1000))]
    if rx:
        cmd += ["--rx", rx]
    p = subprocess.run(cmd + [stream], capture_output=True, text=True)
    if p.returncode != 0:
        raise SystemExit(f"compass-replay failed on {stream} ({mode}): {p.stderr}")
    return p


def replay_rot(stream, cfg, rx):
    """[(t_ms, ROT deg/min or None)] from the sentences compass-replay sends."""
    trace_path = stream[:-4] + ".rot.trace.csv"
    p = run_replay(stream, "vector", cfg, trace_path, rx)
    trace = [int(r["t_ms"]) for r in load_rows(trace_path)]
    # ROT goes out once a second, in a cycle after an HDG: date each by the
    # HDG before it.
    out, last_t, k = [], 0, 0
    for line in p.stdout.splitlines():
        if line.startswith("$HCHDG"):
            last_t = trace[k] if k < len(trace) else last_t
            k += 1
        elif line.startswith("$HCROT"):
            f = line[1:line.index("*")].split(",")
            out.append((last_t, float(f[1]) if f[1] and f[2] == "A" else None))
    return out


def replay(stream, mode, cfg, tag="", rx=None):
    trace = stream[:-4] + f".{mode}{tag}.trace.csv"
    p = run_replay(stream, mode, cfg, trace, rx)
    out = [(int(r["t_ms"]), float(r["heading_deg"]) if r["heading_deg"] else None) for r in load_rows(trace)]
    return out, p.stderr.strip()


def truth_at(rows, cfg, t_ms):
    return float(rows[min(t_ms // cfg.get("row_ms", 10), len(rows) - 1)]["true_heading"])


def errors_from(series, rows, cfg, start_ms, keep=lambda t: True):
    errs, nulls = [], 0
    for t, h in series:
        if t < start_ms or not keep(t):
            continue
        if h is None:
            nulls += 1
            continue
        errs.append((t, metrics.wrap180(h - truth_at(rows, cfg, t))))
    return errs, nulls


# ------------------------------------------------------------------ baselines

def tracker(zs, k=3):
    """The firmware's alpha-beta tracker (heading_tracker.h), in double."""
    a, b = 2.0 ** -k, 2.0 ** -(2 * k + 2)
    h, r, out = None, 0.0, []
    for z in zs:
        if h is None:
            h = z
        else:
            pred = h + r
            e = metrics.wrap180(z - pred)
            h = (pred + a * e) % 360.0
            r += b * e
        out.append(h)
    return out


def compensate(bx, by, pitch, roll, z):
    ct, st = math.cos(math.radians(pitch)), math.sin(math.radians(pitch))
    cp, sp = math.cos(math.radians(roll)), math.sin(math.radians(roll))
    bz = (z + st * bx - ct * sp * by) / (ct * cp)
    xh = ct * bx + st * sp * by + st * cp * bz
    yh = cp * by - sp * bz
    return math.degrees(math.atan2(-yh, xh)) % 360.0


def baselines(cfg, rows):
    """accel and gyro headings at every 20 ms control cycle."""
    sc = ship_motion.Scenario(cfg)
    c = sc.c
    rng = random.Random(c["seed"] + 1000)
    swing_ms = int(c["calibration_swing_s"] * 1000)
    z = c["field_counts"] * math.tan(math.radians(c["dip_deg"]))
    beta = math.radians(c["beta_deg"])
    accel_z, times, gyro = [], [], []
    gyro_h = None
    vib = math.degrees(0.02)  # 0.02 g of vibration: about 1.1 deg of tilt noise
    for t_ms in range(swing_ms, int(c["duration_s"] * 1000), 20):
        m = sc.motion(t_ms / 1000.0)
        row = rows[min(t_ms // c["row_ms"], len(rows) - 1)]
        if row["cmps_s1"] == "":
            continue
        # The sensors corrected with the scenario's own errors (an ideal calibration).
        x = (float(row["cmps_s1"]) - c["offset1"]) / c["gain1"]
        y = ((float(row["cmps_s2"]) - c["offset2"]) / c["gain2"] - x * math.sin(beta)) / math.cos(beta)
        pitch, roll = (math.degrees(a) for a in sc.pendulum_target(m))
        accel_z.append(compensate(x, y, pitch + rng.gauss(0, vib), roll + rng.gauss(0, vib), z))
        times.append(t_ms)
        truth = float(row["true_heading"])
        if gyro_h is None:
            gyro_h = truth
        else:
            gyro_h += (math.degrees(m.d_psi) + 0.05 + rng.gauss(0, 0.05)) * 0.02
        gyro.append((t_ms, gyro_h % 360.0))
    return list(zip(times, tracker(accel_z))), gyro


# ---------------------------------------------------------------------- bench

def bench():
    results, series_by, notes = {}, {}, {}
    for name, (_, _, after, _) in BENCH.items():
        cfg = json.load(open(os.path.join(ROOT, "tools", "streams", "scenarios", f"{name}.json")))
        full = dict(ship_motion.DEFAULTS, **cfg)
        stream = os.path.join(OUT, f"{name}.csv")
        generate(cfg, stream)
        rows = load_rows(stream)
        # An ideal pendulum is told as one (PEND,FN,0): the default model is
        # the ALPS pendulum's, which these streams do not have.
        rx = None
        if full["pendulum"] == "ideal":
            rx = stream[:-4] + ".rx.csv"
            write_rx(rx, [[0, "PKMZC,UNLOCK"], [0, "PKMZC,SET,PEND,FN,0"]])
        per = {}
        for mode in MODES:
            per[mode], note = replay(stream, mode, full, rx=rx)
            if note:
                notes[(name, mode)] = note
        per["accel"], per["gyro"] = baselines(cfg, rows)
        swing = full["calibration_swing_s"] * 1000
        if name == "static_grid":
            hold = full["grid_hold_s"] * 1000
            # The last 2 s of each hold: a step between attitudes is a jump, not a turn.
            keep = lambda t: (t - swing) % hold >= hold - 2000  # noqa: E731
            start = swing
        else:
            keep, start = (lambda t: True), swing + after * 1000
        results[name] = {m: metrics.stats(errors_from(per[m], rows, full, start, keep)[0]) for m in per}
        results[name]["_nulls"] = errors_from(per["vector"], rows, full, start, keep)[1]
        series_by[name] = (full, rows, per, start, keep)
        print(f"bench {name}: " + ", ".join(f"{m} {results[name][m]['max']:.2f}" for m in per), file=sys.stderr)
    return results, series_by, notes


def bench_report(results, notes):
    lines = ["| scenario | MSC.116(73) category | limit | " + " | ".join(MODES + BASELINES) + " |",
             "|---|---|---|" + "---|" * (len(MODES) + len(BASELINES))]
    for name, (cat, limit, _, what) in BENCH.items():
        cells = []
        for m in MODES + BASELINES:
            v = results[name][m]["max"]
            cells.append(f"{v:.2f}{' ✓' if v <= limit else ' ✗'}")
        lines.append(f"| `{name}`: {what} | {cat} | ±{limit:.1f}° | " + " | ".join(cells) + " |")
    t = ["| target | measured max error | bound | met |", "|---|---|---|---|"]
    for what, name, mode, bound in BENCH_TARGETS:
        v = results[name][mode]["max"]
        t.append(f"| {what} | {v:.2f}° | {bound}° | {'yes' if v <= bound else 'no'} |")
    level = results["static_level"]["vector"]
    t.append(f"| calibration (offsets, 10 % gain, 2° skew), level error after the ellipse fit | "
             f"{level['max']:.2f}° max, {abs(level['mean']):.2f}° mean | {CALIBRATION_LEVEL_DEG}° | "
             f"{'yes' if level['max'] <= CALIBRATION_LEVEL_DEG else 'no'} |")
    cal = notes.get(("static_level", "vector"), "").replace("compass-replay: ", "")
    return ("Maximum |heading error| in degrees over each scenario's window.\n\n" + "\n".join(lines) +
            "\n\nBench targets:\n\n" + "\n".join(t) + f"\n\nCalibration in `static_level`: {cal}\n")


def bench_failures(results):
    failed = []
    for name, (cat, limit, _, _) in BENCH.items():
        if cat != "dynamic" and not results[name]["vector"]["max"] <= limit:
            failed.append(f"MSC.116 {cat}: {name} vector {results[name]['vector']['max']:.2f} > {limit}")
    for what, name, mode, bound in BENCH_TARGETS:
        if not results[name][mode]["max"] <= bound:
            failed.append(f"{what}: {results[name][mode]['max']:.2f} > {bound}")
    if not results["static_level"]["vector"]["max"] <= CALIBRATION_LEVEL_DEG:
        failed.append("calibration level error")
    return failed


# ------------------------------------------------------------------------ sea

def sea():
    results, series = {}, {}
    for name, what, cfg, start_s, both in sea_suite.scenarios():
        stream = os.path.join(OUT, f"sea_{name}.csv")
        rx_with = stream[:-4] + ".rx.csv"
        cfg = dict(cfg, rx_commands=sea_suite.commands(cfg, True))
        generate(cfg, stream, rx_with)
        full = dict(ship_motion.DEFAULTS, **cfg)
        rows = load_rows(stream)
        per = {}
        rx_without = stream[:-4] + ".rx-none.csv"
        write_rx(rx_without, sea_suite.commands(cfg, False))
        per["without"], _ = replay(stream, "vector", full, ".without", rx_without)
        if both:
            per["with"], _ = replay(stream, "vector", full, ".with", rx_with)
        results[name] = {k: metrics.stats(errors_from(s, rows, full, start_s * 1000)[0]) for k, s in per.items()}
        if name == "voyage":
            results[name]["settled"] = metrics.stats(
                errors_from(per["with"], rows, full, sea_suite.VOYAGE_SETTLED_FROM_S * 1000)[0])
        results[name]["_what"] = what
        series[name] = (full, rows, per, start_s * 1000)
        r = results[name]
        print(f"sea {name}: " + ", ".join(f"{k} {r[k]['max_demeaned']:.2f}/{r[k]['fast']:.2f}"
                                         for k in per), file=sys.stderr)
    return results, series


def rot():
    """The rate of turn an autopilot reads (issue 13): a steady heading in 5 deg
    of roll at 10 s, and a steady 5 deg/s turn, with the default damping."""
    out = {}
    cases = (("steady", dict(roll=[[5.0, 10.0, 0.0]], pitch=[], heave_amp_m=0.0)),
             ("turn", dict(roll=[], pitch=[], heave_amp_m=0.0, rate_schedule=[[0, 0], [20, 5.0]])))
    for name, over in cases:
        cfg = dict(sea_suite.BASE, **over)
        cfg["rx_commands"] = sea_suite.commands(cfg, True)
        stream = os.path.join(OUT, f"rot_{name}.csv")
        rx = stream[:-4] + ".rx.csv"
        generate(cfg, stream, rx)
        start = (cfg["calibration_swing_s"] + sea_suite.WINDOW_AFTER_SWING_S) * 1000
        rots = [v for t, v in replay_rot(stream, dict(ship_motion.DEFAULTS, **cfg), rx) if t >= start]
        valid = [v for v in rots if v is not None]
        out[name] = {"n": len(rots), "null": len(rots) - len(valid),
                     "max_abs": max(abs(v) for v in valid) if valid else float("nan"),
                     "worst_rel": max(abs(v - 300.0) / 300.0 for v in valid) if valid else float("nan")}
    return out


def rot_report(r):
    s, t = r["steady"], r["turn"]
    return ("| case | measured | bound | met |\n|---|---|---|---|\n"
            f"| steady heading, roll 5°/10 s, real pendulum, compensated: max \\|ROT\\| | {s['max_abs']:.1f} °/min "
            f"({s['n']} sentences) | ≤ 6 °/min | {'yes' if s['max_abs'] <= 6.0 and s['null'] == 0 else 'no'} |\n"
            f"| steady 5°/s turn: worst ROT against 300 °/min | {100 * t['worst_rel']:.1f} % ({t['n']} sentences) | "
            f"≤ 5 % | {'yes' if t['worst_rel'] <= 0.05 and t['null'] == 0 else 'no'} |\n")


def sea_report(results):
    def cell(s, bound_max, bound_fast):
        mark = lambda v, b: " ✓" if v <= b else " ✗"  # noqa: E731
        return (f"{s['max_demeaned']:.2f}{mark(s['max_demeaned'], bound_max)} / {s['rms']:.2f} / "
                f"{s['fast']:.2f}{mark(s['fast'], bound_fast)}")
    lines = ["| scenario | without compensation: max / RMS / fast | with compensation: max / RMS / fast |",
             "|---|---|---|"]
    for name, r in results.items():
        if name == "voyage_ideal":
            continue
        lines.append(f"| `{name}`: {r['_what']} | {cell(r['without'], 1.5, 0.5)} | "
                     f"{cell(r['with'], 1.5, 0.5) if 'with' in r else '—'} |")
    v, vi = results["voyage"]["with"], results["voyage_ideal"]["without"]
    (tm, tf), (im, imf) = sea_suite.VOYAGE_TARGET, sea_suite.VOYAGE_IDEAL_TARGET
    t = ["| case | max, mean removed | fast | bound | met |", "|---|---|---|---|---|",
         f"| the voyage (compensated) | {v['max_demeaned']:.2f}° | {v['fast']:.2f}° | ≤ {tm}°, fast ≤ {tf}° | "
         f"{'yes' if v['max_demeaned'] <= tm and v['fast'] <= tf else 'no'} |",
         f"| the voyage (compensated), from t = {sea_suite.VOYAGE_SETTLED_FROM_S:.0f} s | "
         f"{results['voyage']['settled']['max_demeaned']:.2f}° | {results['voyage']['settled']['fast']:.2f}° | "
         f"(for comparison) | — |",
         f"| the voyage, true-tilt pendulum | {vi['max_demeaned']:.2f}° | {vi['fast']:.2f}° | ≤ {im}°, fast ≤ {imf}° | "
         f"{'yes' if vi['max_demeaned'] <= im and vi['fast'] <= imf else 'no'} |"]
    return ("Degrees, each sentence's heading less the truth, from the window's start: max |error| with its mean "
            "(the alignment) removed, RMS about the mean, and the largest fast component (the error less its "
            "centred 30 s moving average). ✓/✗ against MSC.116(73) 4.3.2.3: ±1.5° and 0.5° fast.\n\n" +
            "\n".join(lines) + "\n\nThe project's own sea targets for the voyage, tighter than MSC.116:\n\n" + "\n".join(t) + "\n")


# ---------------------------------------------------------------------- plots

def plots(bench_series, sea_series):
    try:
        import matplotlib
        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
    except ImportError:
        print("matplotlib not found: plots skipped (apt-get install python3-matplotlib)", file=sys.stderr)
        return
    os.makedirs(IMG, exist_ok=True)
    # 1: error against heading and tilt, per mode, on the static grid.
    cfg, rows, per, start, keep = bench_series["static_grid"]
    fig, axes = plt.subplots(1, 3, figsize=(13, 4))
    for ax, mode in zip(axes, MODES):
        errs, _ = errors_from(per[mode], rows, cfg, start, keep)
        hs, es, tilt = [], [], []
        for t, e in errs:
            r = rows[t // cfg["row_ms"]]
            hs.append(float(r["true_heading"]))
            es.append(e)
            tilt.append(math.hypot(float(r["true_pitch"]), float(r["true_roll"])))
        sc = ax.scatter(hs, es, c=tilt, cmap="viridis", s=6)
        ax.set_title(f"{mode} mode")
        ax.set_xlabel("true heading (deg)")
        ax.set_xlim(0, 360)
        ax.grid(alpha=0.3)
    axes[0].set_ylabel("heading error (deg)")
    fig.colorbar(sc, ax=axes, label="tilt (deg)")
    fig.suptitle("Heading error against heading and tilt (12 headings, tilts to ±20°, dip 53°)")
    fig.savefig(os.path.join(IMG, "error_vs_heading_tilt.png"), dpi=90, bbox_inches="tight")
    plt.close(fig)
    # 2: the paper's Fig. 10.
    cfg, rows, per, start, _ = bench_series["fig10_tilt"]
    swing = cfg["calibration_swing_s"] * 1000
    fig, (ax, ax2) = plt.subplots(2, 1, figsize=(9, 6), sharex=True, gridspec_kw={"height_ratios": [3, 1]})
    for m in MODES + BASELINES:
        pts = [((t - swing) / 1000, h) for t, h in per[m] if t >= swing and h is not None]
        ax.plot([p[0] for p in pts], [p[1] for p in pts], label=m, lw=1.2)
    ax.axhline(222.1, color="k", lw=0.6, ls="--", label="true 222.1°")
    ax.set_ylabel("heading (deg)")
    ax.set_ylim(211, 227)
    ax.legend(ncol=3, fontsize=8)
    ax.grid(alpha=0.3)
    tt = [(int(r["t_ms"]) - swing) / 1000 for r in rows[::10] if int(r["t_ms"]) >= swing]
    pp = [float(r["true_pitch"]) for r in rows[::10] if int(r["t_ms"]) >= swing]
    ax2.plot(tt, pp, color="gray")
    ax2.set_ylabel("pitch (deg)")
    ax2.set_xlabel("time (s)")
    ax2.grid(alpha=0.3)
    fig.suptitle("Heading while pitched 0 → 5 → 0° at 222.1° (after Park & Lee, Fig. 10)")
    fig.savefig(os.path.join(IMG, "fig10_methods.png"), dpi=90, bbox_inches="tight")
    plt.close(fig)
    # 3: the voyage's error in time, without and with compensation, and the
    # compensated error's fast component.
    cfg, rows, per, start = sea_series["voyage"]
    fig, (ax, ax2) = plt.subplots(2, 1, figsize=(11, 6), sharex=True)
    for key, colour in (("without", "tab:red"), ("with", "tab:blue")):
        errs, _ = errors_from(per[key], rows, cfg, start)
        mean = sum(e for _, e in errs) / len(errs)
        ax.plot([t / 1000 for t, _ in errs], [e - mean for _, e in errs], lw=0.7, color=colour,
                label=f"{key} compensation")
        if key == "with":
            fast = metrics.fast_component(errs)
            ax2.plot([t / 1000 for t, _ in fast], [e for _, e in fast], lw=0.7, color=colour)
    for a, b in ((ax, 1.5), (ax2, 0.5)):
        a.axhline(b, color="k", lw=0.5, ls="--")
        a.axhline(-b, color="k", lw=0.5, ls="--")
        a.grid(alpha=0.3)
    ax.set_ylabel("error, mean removed (deg)")
    ax.set_ylim(-8, 8)
    ax.legend(fontsize=8)
    ax2.set_ylabel("fast component (deg)")
    ax2.set_xlabel("time (s)")
    fig.suptitle("The voyage: roll 20°/12 s, pitch 5°/8 s, heave 1.5 m, 7 m/s, turns +2/−3°/s, "
                 "sensor 12 m forward and 8 m up, pendulum 1.2 Hz / 0.5")
    fig.savefig(os.path.join(IMG, "sea_voyage_error.png"), dpi=90, bbox_inches="tight")
    plt.close(fig)


def main():
    check_only = "--check" in sys.argv
    os.makedirs(OUT, exist_ok=True)
    bench_results, bench_series, notes = bench()
    sea_results, sea_series = sea()
    report_commissioning = commissioning.report(commissioning.run(REPLAY, OUT))
    report_rot = rot_report(rot())
    report_bench, report_sea = bench_report(bench_results, notes), sea_report(sea_results)
    print(report_bench)
    print(report_sea)
    print(report_commissioning)
    print(report_rot)
    failed = bench_failures(bench_results)
    for f in failed:
        print(f"FAIL: {f}")
    print(f"must hold: {len(failed)} failed")
    if check_only:
        return 1 if failed else 0
    with open(os.path.join(OUT, "report.md"), "w") as f:
        f.write(report_bench + "\n" + report_sea + "\n" + report_commissioning + "\n" + report_rot)
    readme = os.path.join(ROOT, "README.md")
    doc = open(readme).read()
    for name, text in (("eval", report_bench), ("sea", report_sea), ("commissioning", report_commissioning),
                       ("rot", report_rot)):
        doc = readme_blocks.replace(doc, name, text)
    open(readme, "w").write(doc)
    plots(bench_series, sea_series)
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main())

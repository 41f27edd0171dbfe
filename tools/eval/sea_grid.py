#!/usr/bin/env python3
"""Where MSC.116(73) 4.3.2.3 holds at sea: a grid of the sensor's height
above the roll axis by the roll's amplitude, at two roll periods, with the
compensation told the installation (the sea suite's "with").

    sea_grid.py                 runs the grid, rewrites README's chart
    sea_grid.py --check         runs it, fails when README's chart differs
    options: --jobs N (2), --out DIR (build/eval/grid), COMPASS_REPLAY

Each cell is the sea suite's base case (sea_suite.BASE: a 60 s swing, then
five minutes at sea, pitch 5 deg / 8 s, heave 1.5 m, 7 m/s, the sensor
5 m forward), with the roll and the height of the cell, scored from a
minute after the swing: the largest error with its mean (the alignment)
removed, and the largest fast component (faster than 0.033 Hz). It holds
(✓) when the first is within 1.5 deg and the second within 0.5 deg. The
irregular sea and the +/-3 deg/s turns of the sea suite are rows of their
own. The advice sentence is drawn from the grid, so it changes with it.
"""
import concurrent.futures
import copy
import os
import subprocess
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(os.path.dirname(HERE))
sys.path.insert(0, HERE)
import evaluate  # noqa: E402  (it puts tools/ on the path too)
import readme_blocks  # noqa: E402
import metrics  # noqa: E402
import sea_suite  # noqa: E402
import ship_motion  # noqa: E402

HEIGHTS_M = (0, 2, 4, 6, 8, 10)
ROLLS_DEG = (5, 10, 15, 20)
PERIODS_S = (8, 12)
FORWARD_M = 5.0


def cases():
    """[(key, what, cfg)]"""
    out = []
    for period in PERIODS_S:
        for h in HEIGHTS_M:
            for roll in ROLLS_DEG:
                cfg = copy.deepcopy(sea_suite.BASE)
                cfg.update(roll=[[float(roll), float(period), 0.0]], arm_m=[FORWARD_M, 0.0, float(h)])
                out.append(((period, h, roll), f"roll {roll}° / {period} s, {h} m up", cfg))
    for name, what, cfg, _, _ in sea_suite.scenarios():
        if name in ("irregular", "turn_plus3", "turn_minus3"):
            out.append((name, what, copy.deepcopy(cfg)))
    return out


def run_case(case, out_dir):
    key, _, cfg = case
    tag = key if isinstance(key, str) else "p{}_h{}_r{}".format(*key)
    stream = os.path.join(out_dir, f"grid_{tag}.csv")
    rx = stream[:-4] + ".rx.csv"
    cfg = dict(cfg, rx_commands=sea_suite.commands(cfg, True))
    evaluate.generate(cfg, stream, rx)
    full = dict(ship_motion.DEFAULTS, **cfg)
    rows = evaluate.load_rows(stream)
    series, _ = evaluate.replay(stream, "vector", full, ".with", rx)
    start_ms = (cfg["calibration_swing_s"] + sea_suite.WINDOW_AFTER_SWING_S) * 1000
    errs, _ = evaluate.errors_from(series, rows, full, start_ms)
    s = metrics.stats(errs)
    for suffix in (".csv", ".rx.csv", ".vector.with.trace.csv"):  # a cell's files are 10 MB: keep the json only
        os.remove(stream[:-4] + suffix)
    return key, s["max_demeaned"], s["fast"]


def holds(mx, fast):
    return mx <= sea_suite.MSC_DYNAMIC_DEG and fast <= sea_suite.MSC_FAST_DEG


def cell(mx, fast):
    return f"{'✓' if holds(mx, fast) else '✗'} {mx:.2f} / {fast:.2f}"


def advice(results):
    """One sentence from the grid: the greatest height up to which every cell holds."""
    def all_hold(h):
        return all(holds(*results[(p, h, r)]) for p in PERIODS_S for r in ROLLS_DEG)
    best = None
    for h in HEIGHTS_M:
        if not all_hold(h):
            break
        best = h
    failing = [f"{r}° of {p} s at {h} m" for p in PERIODS_S for h in HEIGHTS_M for r in ROLLS_DEG
               if not holds(*results[(p, h, r)])]
    tell = "and tell the unit its lever arm (`SET,ARM`) and pendulum (`SET,PEND`)"
    if best is None:
        return (f"**Installation advice:** no height of the grid holds at every roll: mount the sensor as low "
                f"as the ship allows, near the roll axis, {tell}.")
    text = (f"**Installation advice:** mount the sensor no higher than {best} m above the roll axis, the lower "
            f"the better, {tell}: up to there the heading holds 4.3.2.3 at every roll of the grid")
    if failing:
        text += "; it does not at " + ", ".join(failing)
    return text + "."


def chart(results, extra):
    lines = [f"Largest error with the mean removed / largest fast component, in degrees; ✓ where MSC.116(73) "
             f"4.3.2.3 holds (≤ {sea_suite.MSC_DYNAMIC_DEG}°, fast ≤ {sea_suite.MSC_FAST_DEG}°), ✗ where it "
             f"does not. The sensor {FORWARD_M:.0f} m forward of the centre of rotation, heading 040°, pitch 5° / 8 s, "
             f"heave 1.5 m, 7 m/s, the installation told, five minutes scored after a calibration swing, on the "
             f"ship-motion generator (`tools/eval/sea_grid.py`).", ""]
    for period in PERIODS_S:
        lines.append(f"| roll period {period} s: height above the roll axis | " +
                     " | ".join(f"roll {r}°" for r in ROLLS_DEG) + " |")
        lines.append("|---|" + "---|" * len(ROLLS_DEG))
        for h in HEIGHTS_M:
            lines.append(f"| {h} m | " + " | ".join(cell(*results[(period, h, r)]) for r in ROLLS_DEG) + " |")
        lines.append("")
    lines.append("| other seas (the sea suite's, sensor 5 m forward and 5 m up) | max / fast |")
    lines.append("|---|---|")
    for what, (mx, fast) in extra:
        lines.append(f"| {what} | {cell(mx, fast)} |")
    lines.append("")
    lines.append(advice(results))
    return "\n".join(lines) + "\n"


def main(argv):
    check = "--check" in argv
    jobs = int(argv[argv.index("--jobs") + 1]) if "--jobs" in argv else 2
    out_dir = argv[argv.index("--out") + 1] if "--out" in argv else os.path.join(ROOT, "build", "eval", "grid")
    os.makedirs(out_dir, exist_ok=True)
    todo = cases()
    whats = {key: what for key, what, _ in todo}
    results = {}
    with concurrent.futures.ProcessPoolExecutor(max_workers=jobs) as pool:
        futures = [pool.submit(run_case, c, out_dir) for c in todo]
        for n, f in enumerate(concurrent.futures.as_completed(futures), 1):
            key, mx, fast = f.result()
            results[key] = (mx, fast)
            print(f"sea grid {n}/{len(todo)}: {whats[key]}: {cell(mx, fast)}", file=sys.stderr, flush=True)
    extra = [(whats[k], results[k]) for k in ("irregular", "turn_plus3", "turn_minus3")]
    text = chart(results, extra)
    print(text)
    status = readme_blocks.write_or_check("seagrid", text, check, "sea_grid", "tools/eval/sea_grid.py")
    if status != 0 or check:
        return status
    # The status table quotes the chart.
    return subprocess.run([sys.executable, os.path.join(ROOT, "tools", "status.py")]).returncode


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))

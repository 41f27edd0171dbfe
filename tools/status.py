#!/usr/bin/env python3
"""README's "Status at a glance", written from README's own generated tables
(Budgets, the sea chart, the evaluation), so that it cannot say other than
they do.

    tools/status.py           rewrites the table between its markers
    tools/status.py --check   fails (1) when the table is not what they give

tools/budgets.sh, tools/eval/run.sh and tools/eval/sea_grid.py run it after
they rewrite their tables; ctest Docs.StatusTable runs --check.
"""
import os
import re
import sys

import readme_blocks  # tools/, beside this file
from readme_blocks import block


def row(text, starts, what):
    for line in text.splitlines():
        if line.startswith(starts):
            return [c.strip() for c in line.strip().strip("|").split("|")]
    raise SystemExit(f"status: no row for {what} in README (a row starting {starts!r})")


def figure(cell, pattern, what):
    m = re.search(pattern, cell)
    if not m:
        raise SystemExit(f"status: {what}: {pattern!r} not in {cell!r}")
    return m


def table(doc):
    budgets = block(doc, "budgets")
    flash = row(budgets, "| dsPIC30F4012 flash, **XC16 v2.10's code generator** via llvm-cbe, linked --gc-sections, "
                "at the Free", "flash at the Free licence")
    words = figure(flash[1], r"([\d,]+) words \(([\d.]+) %", "flash").groups()
    upper = re.search(r"the image ([\d,]+) words \(([\d.]+) %\)", flash[1])
    flash_bound = figure(flash[2], r"^([\d,]+) words", "flash bound").group(1)
    ram = row(budgets, "| dsPIC30F4012 RAM: .data + .bss from XC16's link", "RAM")
    ram_m = figure(ram[1], r"([\d,]+) \+ ([\d,]+) = ([\d,]+) B", "RAM").groups()
    ram_bound, ram_goal = figure(ram[2], r"([\d,]+) B \(goal ([\d,]+) B\)", "RAM bound").groups()
    number = lambda text: int(text.replace(",", ""))  # noqa: E731
    ram_ok = number(ram_m[2]) <= number(ram_bound)
    ram_goal_met = number(ram_m[2]) <= number(ram_goal)
    model_rows = [line for line in budgets.splitlines() if "cycles per update, worst / mean, **instruction model**" in line]
    if not model_rows:
        raise SystemExit("status: no instruction model's CPU rows in Budgets")
    free_cpu = max(float(figure(r, r"Free [\d,]+ / [\d,]+ \([^)]*\), ([\d.]+) %", "Free CPU").group(1)) for r in model_rows)
    pro_cpu = max(float(figure(r, r"PRO [\d,]+ / [\d,]+ \([^)]*\), ([\d.]+) %", "PRO CPU").group(1)) for r in model_rows)
    estimate = [float(m.group(1)) for line in budgets.splitlines() if "**estimate** from the AVR" in line
                for m in re.finditer(r"([\d.]+) % of Fcy at 50 Hz", line)]
    if not estimate:
        raise SystemExit("status: no AVR estimate of the CPU in Budgets")
    grid = block(doc, "seagrid")
    grid_cells = [c for line in grid.splitlines() if line.startswith("| ") and " m |" in line[:8]
                  for c in line.split("|")[2:-1]]
    held = sum(c.strip().startswith("✓") for c in grid_cells)
    others = [(r[0], r[1].startswith("✓")) for r in
              ([c.strip() for c in line.strip().strip("|").split("|")] for line in grid.splitlines()
               if line.startswith("| ") and ("irregular" in line or "turning" in line))]
    failing = [w.split(":")[0].replace("`", "") for w, ok in others if not ok]
    evaluation = block(doc, "eval")
    static = [line for line in evaluation.splitlines() if "| static |" in line or "| follow-up" in line]
    vector_ok = sum(line.split("|")[6].strip().endswith("✓") for line in static)

    rows = [
        ("The firmware's logic: heading chain, sea compensation, calibration, commands, NMEA",
         "✓ tested on the host (`tools/test-all.sh`), under ASan, UBSan and libFuzzer"),
        ("A 16-bit `int`, bare metal",
         "✓ the same firmware on an AVR proxy under simavr: NMEA byte-identical to the host's"),
        ("Clients",
         "✓ gpsd and the Signal K NMEA 0183 parser read what it sends; `compass-live` serves a pty"),
        ("A voyage recorded on the unit's line (`$PKMZD`), replayed on the desk",
         "✓ every sentence back byte for byte from power-up (HDG, HDT, THS, ROT, ALR, RAW), compass-live "
         "acting as the unit, but ALR's UTC, which the recording does not carry "
         "(`ctest -R Tool.RecordAndReplay`); ✗ never recorded on a ship"),
        ("The dsPIC30F4012 drivers",
         "✓ on a register model of the part written from Microchip's manuals; ✗ not on a part"),
        ("The dsPIC30F4012 image, XC16's code, executed",
         "✓ on an instruction model of the part (tools/dspic-run, the register model as its board): from the reset "
         "vector, its UART byte for byte compass-replay's on the paper's Fig. 6, the vector seaway with ARM, PEND and "
         "SPEED (Free and PRO), RAW and commands at 38400, a GNSS swing, a blank unit's commissioning (Free and PRO) "
         "and a swing with SAVE and REBOOT (Free and PRO); its traps and watchdog reset as named "
         "(`ctest -L xc16 -R DspicRun`); ✗ XC16's code generator via llvm-cbe and the project's runtime helpers, not "
         "XC-DSC's build; not on a part"),
        ("Flash: does the image fit?",
         f"{'✓' if number(words[0]) <= number(flash_bound) else '✗'} {words[0]} of 16,384 words ({words[1]} %), "
         f"measured with XC16 v2.10's code generator via llvm-cbe at the Free licence, with the project's runtime "
         f"helpers: {'within' if number(words[0]) <= number(flash_bound) else 'over'} the {flash_bound}-word "
         f"(90 %) bound that the measurement's 10–15 % needs"
         + (f"; {upper.group(1)} words ({upper.group(2)} %) with GCC's generic libgcc2.c helpers, the upper bound"
            if upper else "")
         + ("" if number(words[0]) <= 12288 else "; ✗ over the goal of 12,288")),
        ("RAM: does it fit?",
         f"{'✓' if ram_ok else '✗'} {ram_m[2]} of the part's 2,048 B ({ram_m[0]} static, XC16's link, + {ram_m[1]} "
         f"stack, the deepest of four figures, the instruction model's painted mark among them): "
         f"{'within' if ram_ok else 'over'} the project's {ram_bound} B "
         f"bound, which keeps a margin for the stack"
         + ("" if ram_goal_met else f"; ✗ over the goal of {ram_goal} B")),
        ("CPU",
         f"{'✓' if free_cpu <= 25 else '✗'} {free_cpu:.1f} % of the dsPIC's cycles at the worst update, the Free "
         f"(default) image on the instruction model, "
         + ("within" if free_cpu <= 25 else "over") + " the 25 % budget"
         + ("" if free_cpu <= 20 else ", over the 20 % goal")
         + f"; {'✓' if pro_cpu <= 25 else '✗'} PRO's image {pro_cpu:.1f} %"
         + (" (over the budget: cc1 -Os makes variable shifts loops)" if pro_cpu > 25 else "")
         + f"; the AVR's count ÷ 3 estimated {max(estimate):.1f} %"),
        ("Built by MPLAB XC-DSC, flashed, run on a dsPIC30F4012",
         "✗ never: no XC-DSC, programmer or part here (the build is written and configured, not run)"),
        ("MSC.116(73) static and follow-up accuracy",
         f"✓ vector mode within the limits on {vector_ok} of {len(static)} bench scenarios, on the "
         f"project's own ship-motion generator"),
        ("MSC.116(73) 4.3.2.3 at sea",
         f"✓ on {held} of {len(grid_cells)} regular seas of the chart below, on the generator only; "
         + (f"✗ on the chart's other seas: {', '.join(failing)}" if failing else "✓ on its other seas too")),
    ]
    out = ["| | status |", "|---|---|"] + [f"| {a} | {b} |" for a, b in rows]
    return "\n".join(out) + "\n"


def main(argv):
    return readme_blocks.write_or_check("status", table(open(readme_blocks.README).read()), "--check" in argv,
                                        "status", "tools/status.py")


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))

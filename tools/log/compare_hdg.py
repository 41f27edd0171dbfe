#!/usr/bin/python3
"""compare_hdg: the unit's HDG lines against a replay's of its recording.

usage: tools/log/compare_hdg.py LOG REPLAY_OUTPUT STREAM.csv [--period-ms 20] [--identical]

LOG is the recording (tools/compass-tool record, or bare sentences),
REPLAY_OUTPUT what compass-replay wrote on its stream (log2stream's
STREAM.csv, whose first row is the unit's cycle the replay's first is).
Each HDG is taken as its cycle's: the RAW line before it gives the cycle
(RAW was on, in the unit and in the replay). Prints how many cycles both
sent HDG in, how many of those lines are the same byte for byte, the
first that differs, and after how long the replayed heading stays within
0.1 deg (and 0.5 deg) of the unit's. --identical: exit 1 unless every line is the same.
"""
import argparse
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import log2stream  # noqa: E402


def hdg_by_cycle(lines):
    """{cycle: HDG line} from a sequence of sentences (RAW's seq unwrapped)."""
    out, cycle, turn, last = {}, None, 0, None
    for line in lines:
        line = line.strip()
        if line.startswith("$PKMZD,"):
            seq = int(line.split(",")[1], 16)
            if last is not None and seq < last:
                turn += 1
            last = seq
            cycle = turn * 65536 + seq
        elif line.startswith("$HCHDG,") and cycle is not None and cycle not in out:
            out[cycle] = line
    return out


def heading(line):
    f = line.split("*")[0].split(",")
    return float(f[1]) if len(f) > 1 and f[1] else None


def main(argv):
    ap = argparse.ArgumentParser(prog="compare_hdg", description=__doc__.split("\n\n")[0])
    ap.add_argument("log")
    ap.add_argument("replay")
    ap.add_argument("stream")
    ap.add_argument("--period-ms", type=int, default=20)
    ap.add_argument("--identical", action="store_true")
    a = ap.parse_args(argv)
    unit_lines = [text for _, text, _ in log2stream.read_log(a.log)]
    with open(a.replay, errors="replace") as f:
        replay_lines = f.read().splitlines()
    with open(a.stream) as f:
        f.readline()
        first_t = int(f.readline().split(",")[0])
    offset = first_t // a.period_ms  # unit cycle = replay cycle + offset
    unit = hdg_by_cycle(unit_lines)
    replay = {c + offset: l for c, l in hdg_by_cycle(replay_lines).items()}
    common = sorted(set(unit) & set(replay))
    if not common:
        print("compare_hdg: no cycle in which both sent HDG", file=sys.stderr)
        return 1
    same = [c for c in common if unit[c] == replay[c]]
    differ = [c for c in common if unit[c] != replay[c]]
    def far(limit):
        return [c for c in common if unit[c] != replay[c] and (
            heading(unit[c]) is None or heading(replay[c]) is None
            or abs((heading(unit[c]) - heading(replay[c]) + 180) % 360 - 180) > limit + 1e-9)]

    def settles(limit):
        out = far(limit)
        return 0.0 if not out else (out[-1] - common[0] + 1) * a.period_ms / 1000

    print(f"{len(common)} cycles with HDG in both, {len(same)} the same byte for byte")
    if differ:
        print(f"first differing at the replay's {(differ[0] - common[0]) * a.period_ms / 1000:.2f} s: "
              f"unit {unit[differ[0]]} replay {replay[differ[0]]}")
    print(f"within 0.1 deg of the unit's from {settles(0.1):.2f} s, within 0.5 deg from {settles(0.5):.2f} s "
          f"of the replay on "
          f"({(common[-1] - common[0] + 1) * a.period_ms / 1000:.2f} s compared)")
    if a.identical and differ:
        return 1
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))

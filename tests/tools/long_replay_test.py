#!/usr/bin/env python3
"""compass-replay on a long recording (ctest Replay.LongStreamFlatMemory).

An hour of generated sea, at 50 rows a second, replayed by the optimised
build (the sanitised one keeps freed memory in quarantine, so its RSS says
nothing about the replay's): the peak RSS must stay under 64 MB, the first
sentence must reach a pipe while the replay is still running, and every
HDG must be there at the end. A --rx line timed after the stream's end is
named on stderr.

    long_replay_test.py COMPASS_REPLAY WORK_DIR
"""
import json
import os
import resource
import subprocess
import sys
import unittest

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(os.path.dirname(HERE))
GENERATOR = os.path.join(ROOT, "tools", "streams", "ship_motion.py")
CHECKSUM = os.path.join(ROOT, "tools", "nmea-checksum")

REPLAY = sys.argv.pop(1) if len(sys.argv) > 1 else os.path.join(ROOT, "build", "bench", "bin", "compass-replay")
WORK = sys.argv.pop(1) if len(sys.argv) > 1 else "/tmp/long_replay"

HOUR_S = 3600
ROW_MS = 20
RSS_LIMIT_KB = 64 * 1024


def hour_stream():
    """An hour's straight leg in a 5 deg, 10 s roll, with one slow turn."""
    os.makedirs(WORK, exist_ok=True)
    path = os.path.join(WORK, "hour.csv")
    if not os.path.exists(path):
        scenario = os.path.join(WORK, "hour.json")
        with open(scenario, "w") as f:
            json.dump({"seed": 7, "duration_s": HOUR_S, "row_ms": ROW_MS, "heading0_deg": 40.0,
                       "roll_amp_deg": 5.0, "roll_period_s": 10.0,
                       "rate_schedule": [[0, 0], [1800, 0.2], [1900, 0]]}, f)
        subprocess.run([sys.executable, GENERATOR, scenario, path + ".tmp"], check=True)
        os.replace(path + ".tmp", path)
    return path


class LongStream(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        cls.stream = hour_stream()

    def test_an_hour_streams_with_flat_memory(self):
        proc = subprocess.Popen([REPLAY, self.stream], stdout=subprocess.PIPE, stderr=subprocess.PIPE)
        first = proc.stdout.readline()
        still_running = proc.poll() is None
        rest = proc.stdout.read()
        err = proc.stderr.read().decode()
        self.assertEqual(proc.wait(), 0, err)
        peak_kb = resource.getrusage(resource.RUSAGE_CHILDREN).ru_maxrss
        print(f"an hour's stream ({os.path.getsize(self.stream) / 1e6:.1f} MB): peak RSS {peak_kb / 1024:.1f} MB")
        self.assertTrue(first.startswith(b"$"), first)
        self.assertTrue(still_running, "the first sentence reached the pipe only after the replay ended")
        self.assertLess(peak_kb, RSS_LIMIT_KB)
        # HDG every 100 ms from the first cycle to the stream's last row.
        hdg = (first + rest).count(b"HDG,")
        self.assertGreaterEqual(hdg, HOUR_S * 10 - 10)
        self.assertLessEqual(hdg, HOUR_S * 10)

    def test_an_rx_line_after_the_end_is_named(self):
        short = os.path.join(WORK, "short.csv")
        with open(self.stream) as src, open(short, "w") as dst:
            for i, line in enumerate(src):
                dst.write(line)
                if i == 101:  # the header and 2 s of rows
                    break
        rx = os.path.join(WORK, "late.rx.csv")
        lines = subprocess.run([sys.executable, CHECKSUM, "PKMZC,GET,MODE", "PKMZC,GET,DIP"],
                               check=True, capture_output=True, text=True).stdout.split()
        with open(rx, "w") as f:
            f.write(f"t_ms,line\n500,{lines[0]}\n5000,{lines[1]}\n")
        p = subprocess.run([REPLAY, "--rx", rx, short], capture_output=True, text=True)
        self.assertEqual(p.returncode, 0, p.stderr)
        self.assertIn("$PKMZR,MODE,", p.stdout)
        self.assertNotIn("$PKMZR,DIP,", p.stdout)
        self.assertIn("1 --rx lines timed at or after the stream's last row were not sent", p.stderr)


if __name__ == "__main__":
    unittest.main(verbosity=2)

#!/usr/bin/env python3
"""tools/installation/pendulum_decay.py (ctest Installation.PendulumDecay).

The fit against releases integrated here by RK4 (not the closed form the
tool fits): FN and ZETA come back, from bare sentences and from stamped
rows, through a corrupted line; each way a log cannot give them is
refused with its reason. Then the whole test through the firmware: the
generator's release, the unit's own XDR (compass-replay at 38400 baud),
the tool's answer, and the unit taking the SET lines the tool prints.

    pendulum_decay_test.py COMPASS_REPLAY
"""
import json
import math
import os
import random
import subprocess
import sys
import tempfile
import unittest

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(os.path.dirname(HERE))
TOOL = os.path.join(ROOT, "tools", "installation", "pendulum_decay.py")
GENERATOR = os.path.join(ROOT, "tools", "streams", "ship_motion.py")
sys.path.insert(0, os.path.dirname(TOOL))
sys.path.insert(0, os.path.join(ROOT, "tools", "streams"))
import pendulum_decay as pd  # noqa: E402
from ship_motion import nmea_sentence as sentence  # noqa: E402

REPLAY = sys.argv.pop(1) if len(sys.argv) > 1 else os.path.join(ROOT, "build", "host", "bin", "compass-replay")


def release(fn, zeta, deflection=10.0, period_s=0.02, held_s=1.0, after_s=6.0, noise=0.05, seed=1):
    """(t, roll) of a pendulum held `deflection` off, let go at held_s: RK4 of
    x'' = -2 zeta wn x' - wn^2 x in 1 ms steps, sampled every period_s, with
    noise and XDR's 0.1 deg steps."""
    wn, h = 2 * math.pi * fn, 0.001
    rng = random.Random(seed)
    x, v, t, out = deflection, 0.0, 0.0, []
    every = int(round(period_s / h))
    for k in range(int(round((held_s + after_s) / h)) + 1):
        if k % every == 0:
            out.append((t, round(x + rng.gauss(0, noise), 1)))
        if t >= held_s:
            def acc(xx, vv):
                return -2 * zeta * wn * vv - wn * wn * xx
            k1x, k1v = v, acc(x, v)
            k2x, k2v = v + h / 2 * k1v, acc(x + h / 2 * k1x, v + h / 2 * k1v)
            k3x, k3v = v + h / 2 * k2v, acc(x + h / 2 * k2x, v + h / 2 * k2v)
            k4x, k4v = v + h * k3v, acc(x + h * k3x, v + h * k3v)
            x += h / 6 * (k1x + 2 * k2x + 2 * k3x + k4x)
            v += h / 6 * (k1v + 2 * k2v + 2 * k3v + k4v)
        t += h
    return out


def xdr(roll, pitch=0.0):
    return sentence(f"HCXDR,A,{pitch:.1f},D,PTCH,A,{roll:.1f},D,ROLL")


def bare_log(samples):
    # The unit's other sentences between them, as a log has them.
    lines = []
    for k, (_, r) in enumerate(samples):
        if k % 5 == 0:
            lines.append(sentence("HCHDG,40.0,,,,"))
        lines.append(xdr(r))
    return lines


def run_tool(*args):
    return subprocess.run([sys.executable, TOOL, *args], capture_output=True, text=True)


class Fit(unittest.TestCase):
    def test_fn_and_zeta_come_back_from_a_release(self):
        for fn, zeta in ((1.2, 0.5), (1.5, 0.2), (0.5, 0.1), (3.0, 0.4), (0.8, 0.7)):
            r = pd.read_decay(pd.read_log(bare_log(release(fn, zeta)), 20))
            self.assertEqual(r["axis"], "ROLL")
            self.assertAlmostEqual(r["fn_hz"], fn, delta=0.01 * fn, msg=f"{fn} {zeta}")
            self.assertAlmostEqual(r["zeta"], zeta, delta=0.02, msg=f"{fn} {zeta}")
            self.assertAlmostEqual(r["release_s"], 1.0, delta=0.02)

    def test_stamped_rows_with_a_loggers_jitter(self):
        rng = random.Random(5)
        rows = ["t_ms,line"] + [f"{round(t * 1000 + rng.uniform(-3, 3))},{xdr(r)}" for t, r in release(1.2, 0.5)]
        r = pd.read_decay(pd.read_log(rows, None))
        self.assertAlmostEqual(r["fn_hz"], 1.2, delta=0.024)
        self.assertAlmostEqual(r["zeta"], 0.5, delta=0.03)

    def test_a_corrupted_xdr_keeps_its_place_in_time(self):
        lines = [xdr(r) for _, r in release(1.2, 0.3)]
        lines[70] = lines[70][:-2] + "00"  # in the ringing
        samples = pd.read_log(lines, 20)
        self.assertEqual(len(samples), len(lines))
        self.assertIsNone(samples[70][1])
        self.assertAlmostEqual(samples[71][0], 71 * 0.02, places=9)
        r = pd.read_decay(samples)
        self.assertAlmostEqual(r["fn_hz"], 1.2, delta=0.012)
        self.assertAlmostEqual(r["zeta"], 0.3, delta=0.02)

    def test_the_set_lines_carry_the_rounded_values(self):
        r = pd.read_decay(pd.read_log(bare_log(release(1.2, 0.5)), 20))
        fn, zeta = pd.set_commands(r)
        self.assertEqual(fn, sentence(f"PKMZC,SET,PEND,FN,{r['fn_hz']:.2f}"))
        self.assertEqual(zeta, sentence(f"PKMZC,SET,PEND,ZETA,{r['zeta']:.2f}"))


class Refusals(unittest.TestCase):
    def refused(self, samples, words):
        with self.assertRaises(pd.Refused) as e:
            pd.read_decay(samples)
        self.assertIn(words, str(e.exception))

    def test_overdamped_has_no_overshoot_to_read(self):
        self.refused(pd.read_log(bare_log(release(1.2, 1.3)), 20), "no overshoot above the noise")

    def test_a_log_that_starts_after_the_release(self):
        late = [(t, r) for t, r in release(1.2, 0.3) if t > 3.0]
        self.refused(pd.read_log(bare_log(late), 20), "starts 0.0 deg from where the pendulum settles")

    def test_too_few_samples_a_period(self):
        self.refused(pd.read_log(bare_log(release(2.5, 0.1, period_s=0.15)), 150), "log faster")

    def test_a_disturbed_decay_is_not_second_order(self):
        s = [(t, r + (3.0 if 2.0 < t < 2.6 else 0.0)) for t, r in release(1.2, 0.3)]  # the pendulum touched
        self.refused(pd.read_log(bare_log(s), 20), "not a second-order ringing")

    def test_no_xdr_at_all(self):
        self.refused(pd.read_log([sentence("HCHDG,40.0,,,,")] * 50, 20), "no XDR pitch or roll")

    def test_bad_arguments_and_logs_exit_2(self):
        with tempfile.TemporaryDirectory() as d:
            bare = os.path.join(d, "bare.log")
            with open(bare, "w") as f:
                f.write("\n".join(bare_log(release(1.2, 0.5))) + "\n")
            self.assertEqual(run_tool(bare).returncode, 2)  # bare lines need --period-ms
            mixed = os.path.join(d, "mixed.log")
            with open(mixed, "w") as f:
                f.write("0," + xdr(10.0) + "\n" + xdr(10.0) + "\n")
            self.assertEqual(run_tool(mixed).returncode, 2)
            self.assertEqual(run_tool(os.path.join(d, "none.log"), "--period-ms", "20").returncode, 2)
            self.assertEqual(run_tool(bare, "--period-ms", "0").returncode, 2)
            ok = run_tool(bare, "--period-ms", "20")
            self.assertEqual(ok.returncode, 0, ok.stderr)
            self.assertIn("FN 1.20 Hz, ZETA 0.50", ok.stdout)


class ThroughTheFirmware(unittest.TestCase):
    """The generator's release, read back from the unit's own XDR."""

    # At 38400 baud every cycle is a slot: XDR every 20 ms, the other
    # sentences but HDG off so that it never waits (README, "Measuring the
    # pendulum").
    SETUP = ["PKMZC,UNLOCK", "PKMZC,SET,SENT,HDT,0", "PKMZC,SET,SENT,THS,0", "PKMZC,SET,SENT,ROT,0",
             "PKMZC,SET,SENT,XDR,20"]

    def replay(self, d, name, cfg, commands):
        stream, rx = os.path.join(d, name + ".csv"), os.path.join(d, name + ".rx.csv")
        with open(os.path.join(d, name + ".json"), "w") as f:
            json.dump(cfg, f)
        subprocess.run([sys.executable, GENERATOR, os.path.join(d, name + ".json"), stream], check=True)
        with open(rx, "w") as f:
            f.write("t_ms,line\n" + "".join(f"0,{c if c.startswith('$') else sentence(c)}\n" for c in commands))
        p = subprocess.run([REPLAY, "--mode", "vector", "--baud", "38400", "--rx", rx, stream],
                           capture_output=True, text=True)
        self.assertEqual(p.returncode, 0, p.stderr)
        return p.stdout

    def test_the_units_xdr_gives_the_pendulums_fn_and_zeta(self):
        with tempfile.TemporaryDirectory() as d:
            for fn, zeta, pitch, roll in ((1.2, 0.5, 0.0, 10.0), (1.5, 0.3, -8.0, 0.0)):
                cfg = {"seed": 4, "duration_s": 8.0, "row_ms": 10, "pendulum": "dynamic", "pendulum_fn_hz": fn,
                       "pendulum_zeta": zeta, "pendulum_release": [2.0, pitch, roll], "pot_noise": 1.2,
                       "heading0_deg": 40.0}
                log = os.path.join(d, "unit.log")
                with open(log, "w") as f:
                    f.write(self.replay(d, "release", cfg, self.SETUP))
                p = run_tool(log, "--period-ms", "20")
                self.assertEqual(p.returncode, 0, p.stderr)
                self.assertTrue(p.stdout.startswith("pitch" if pitch else "roll"), p.stdout)
                with open(log) as f:
                    r = pd.read_decay(pd.read_log(f.read().splitlines(), 20))
                self.assertAlmostEqual(r["fn_hz"], fn, delta=0.02 * fn)
                self.assertAlmostEqual(r["zeta"], zeta, delta=0.03)
                # The unit takes what the tool prints.
                sets = [ln for ln in p.stdout.splitlines() if ln.startswith("$PKMZC")]
                self.assertEqual(len(sets), 2)
                answers = self.replay(d, "told", cfg, ["PKMZC,UNLOCK"] + sets + ["PKMZC,GET,PEND,FN",
                                                                                 "PKMZC,GET,PEND,ZETA"])
                self.assertEqual(answers.count(sentence("PKMZR,OK,PEND")), 2, answers)
                self.assertIn(sentence(f"PKMZR,PEND,FN,{r['fn_hz']:.2f}"), answers)
                self.assertIn(sentence(f"PKMZR,PEND,ZETA,{r['zeta']:.2f}"), answers)


if __name__ == "__main__":
    unittest.main()

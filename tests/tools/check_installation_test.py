#!/usr/bin/env python3
"""tools/installation/check_installation.py (ctest Installation.*).

The fit's weights against what a quadratic fit must do; the receive line's
rewriting against checksums from the README's session; and the whole check
on a generated straight leg at sea whose arm is known: told the truth it
passes, told a wrong height it fails and finds the true one, and a value
the firmware refuses is an error, not a score.

    check_installation_test.py COMPASS_REPLAY
"""
import copy
import os
import subprocess
import sys
import tempfile
import unittest

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(os.path.dirname(HERE))
TOOL = os.path.join(ROOT, "tools", "installation", "check_installation.py")
sys.path.insert(0, os.path.dirname(TOOL))
sys.path.insert(0, os.path.join(ROOT, "tools", "eval"))
sys.path.insert(0, os.path.join(ROOT, "tools", "streams"))
import check_installation as ci  # noqa: E402
import evaluate  # noqa: E402
import sea_suite  # noqa: E402

REPLAY = sys.argv.pop(1) if len(sys.argv) > 1 else os.path.join(ROOT, "build", "host", "bin", "compass-replay")


class QuadraticFit(unittest.TestCase):
    def test_weights_sum_to_one_and_reproduce_a_quadratic(self):
        for m in (2, 7, 150):
            w = ci.quadratic_fit_weights(m)
            self.assertAlmostEqual(sum(w), 1.0, places=12)
            # a centred fit reproduces any polynomial of degree 2: sum w_k k = 0, sum w_k k^2 = 0
            self.assertAlmostEqual(sum(wk * (k - m) for k, wk in enumerate(w)), 0.0, places=9)
            self.assertAlmostEqual(sum(wk * (k - m) ** 2 for k, wk in enumerate(w)), 0.0, places=6)

    def test_a_turn_that_accelerates_leaves_no_residual(self):
        t = [k * 0.1 for k in range(900)]
        h = [(40.0 + 2.0 * x + 0.01 * x * x) % 360.0 for x in t]  # through north, unwrapped by the fit
        r = ci.fast_residuals(t, h)
        self.assertEqual(len(r), 900 - 300)
        self.assertLess(max(abs(x) for x in r), 1e-6)

    def test_a_null_breaks_the_run(self):
        t = [k * 0.1 for k in range(700)]
        h = [10.0] * 700
        h[350] = None
        self.assertEqual(len(ci.fast_residuals(t, h)), (350 - 300) + (349 - 300))


class ReceiveLine(unittest.TestCase):
    def test_the_setting_is_rewritten_with_its_checksum(self):
        rows = [("0", "$PKMZC,UNLOCK*73"), ("0", "$PKMZC,SET,ALIGN,0.0*42"), ("5", "$GPRMC,x*00")]
        out = ci.rx_with(rows, "ALIGN", 3.0, 1)
        self.assertEqual(ci.told_in(rows, "ALIGN"), "0.0")
        self.assertEqual(out[1], ("0", "$PKMZC,SET,ALIGN,3.0*41"))  # README's session
        self.assertEqual(out[2], rows[2])

    def test_an_absent_setting_is_added_after_the_unlock(self):
        out = ci.rx_with([("0", "$GPRMC,x*00")], "ALIGN", 3.0, 1)
        self.assertIsNone(ci.told_in([("0", "$GPRMC,x*00")], "ALIGN"))
        self.assertEqual([l for _, l in out], ["$PKMZC,UNLOCK*73", "$PKMZC,SET,ALIGN,3.0*41", "$GPRMC,x*00"])


class AtSea(unittest.TestCase):
    """A calibration swing, then two minutes on a straight leg: roll 20 deg / 12 s,
    pitch 5 deg / 8 s, heave 1.5 m, 7 m/s, the sensor 12 m forward and 8 m up."""

    @classmethod
    def setUpClass(cls):
        cls.dir = tempfile.TemporaryDirectory()
        cfg = copy.deepcopy(sea_suite.VOYAGE)
        cfg.update(duration_s=230.0, rate_schedule=[[0, 0]])
        cls.stream = os.path.join(cls.dir.name, "leg.csv")
        cls.rx = os.path.join(cls.dir.name, "leg.rx.csv")
        cfg["rx_commands"] = sea_suite.commands(cfg, True)
        evaluate.generate(cfg, cls.stream, cls.rx)

    @classmethod
    def tearDownClass(cls):
        cls.dir.cleanup()

    def run_tool(self, rx, values):
        return subprocess.run([sys.executable, TOOL, "--replay", REPLAY, "--rx", rx, "--setting", "ARM,Z",
                               "--values", values, "--from-s", "120", "--dip", "53",
                               "--calibrate-first-ms", "90000", self.stream], capture_output=True, text=True)

    def check(self, rx):
        p = self.run_tool(rx, "6:10:1")
        print(p.stdout, end="")
        least = next(l for l in p.stdout.splitlines() if l.startswith("least:"))
        parabola = float(least.split("parabola ")[1].split(")")[0])
        return p.returncode, parabola

    def test_the_true_height_passes(self):
        rc, parabola = self.check(self.rx)
        self.assertEqual(rc, 0)
        self.assertAlmostEqual(parabola, 8.0, delta=0.5)

    def test_a_wrong_height_is_found_out(self):
        wrong = os.path.join(self.dir.name, "wrong.rx.csv")
        with open(self.rx) as f, open(wrong, "w") as g:
            for line in f:
                if ",$PKMZC,SET,ARM,Z," in line:
                    t = line.split(",", 1)[0]
                    line = f"{t},{ci.sentence('PKMZC,SET,ARM,Z,5.0')}\n"
                g.write(line)
        rc, parabola = self.check(wrong)
        self.assertEqual(rc, 1)
        self.assertAlmostEqual(parabola, 8.0, delta=0.5)

    def test_a_recording_of_the_leg_checked_by_compass_tool(self):
        # The unit: the firmware on the register model (compass-replay) on
        # this leg, RAW every 20 ms at 38400 baud, its GET,ALL at the end
        # for its backup; its line is the recording.
        unit_rx = os.path.join(self.dir.name, "unit.rx.csv")
        with open(self.rx) as f:
            rows = f.read().splitlines()[1:]
        rows.append(f"226000,{ci.sentence('PKMZC,UNLOCK')}")
        rows.append(f"226000,{ci.sentence('PKMZC,GET,ALL')}")
        rows.sort(key=lambda r: int(r.split(",", 1)[0]))
        rows.insert(next(i for i, r in enumerate(rows) if "UNLOCK" in r) + 1,
                    rows[next(i for i, r in enumerate(rows) if "UNLOCK" in r)].split(",", 1)[0] + ","
                    + ci.sentence("PKMZC,SET,SENT,RAW,20"))
        with open(unit_rx, "w") as f:
            f.write("t_ms,line\n" + "\n".join(rows) + "\n")
        unit = subprocess.run([REPLAY, "--baud", "38400", "--dip", "53", "--calibrate-first-ms", "90000",
                               "--rx", unit_rx, self.stream], capture_output=True, text=True)
        self.assertEqual(unit.returncode, 0, unit.stderr)
        log = os.path.join(self.dir.name, "leg.log")
        with open(log, "w") as f:
            f.write(unit.stdout)
        answers, inside = [], False
        for line in unit.stdout.splitlines():
            body = line[1:].split("*")[0]
            if body == "PKMZR,OK,ALL":
                break
            if body.startswith("PKMZR,MODE,"):
                inside = True
            if inside and body.startswith("PKMZR,") and not body.startswith(("PKMZR,OK,", "PKMZR,CAL,")):
                answers.append(body[len("PKMZR,"):])
        self.assertEqual(len(answers), 67)
        backup = os.path.join(self.dir.name, "leg.json")
        with open(backup, "w") as f:
            import json
            json.dump({"firmware": "test", "layout": 4, "answers": answers}, f)
        p = subprocess.run([sys.executable, os.path.join(ROOT, "tools", "compass-tool"), "--port", "/dev/null",
                            "check-install", log, "--setting", "ARM,Z", "--values", "6:10:1", "--backup", backup,
                            "--from-s", "30", "--replay", REPLAY], capture_output=True, text=True)
        print(p.stdout, end="")
        self.assertIn("ARM,Z as installed: 8.0", p.stdout)
        self.assertEqual(p.returncode, 0, p.stdout + p.stderr)
        least = next(l for l in p.stdout.splitlines() if l.startswith("least:"))
        self.assertAlmostEqual(float(least.split("parabola ")[1].split(")")[0]), 8.0, delta=0.5)

    def test_a_value_the_firmware_refuses_is_an_error(self):
        # ARM is +/-50.0 m: 60 would leave the told 8 m in place and score it twice.
        p = self.run_tool(self.rx, "8,60")
        self.assertEqual(p.returncode, 2)
        self.assertIn("refused ARM,Z 60: $PKMZR,ERR,ARM,RANGE", p.stderr)


if __name__ == "__main__":
    unittest.main(verbosity=2)

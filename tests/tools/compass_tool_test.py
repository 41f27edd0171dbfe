#!/usr/bin/env python3
"""tools/compass-tool against compass-live's pty, the real serial path, with
no mock of the unit (ctest Tool.*).

    compass_tool_test.py COMPASS_LIVE COMPASS_REPLAY DATA_DIR

- errors: no such port (2); a port where nothing talks (3, in about 3 s); a
  talker that never answers (5, the command named); a refusal (4, the
  $PKMZR,ERR line shown);
- calibrate on a blank unit with the simulator kit's swing and its RMC:
  the verdict and the 18 sectors of compass-replay --calibrate-first-ms on
  the same stream, DEV fitted, the card drawn, SAVE, and the heading after
  it within 0.1 deg of the replay's;
- info after it: calibrated, the card, the line speed, the reset cause;
- pendulum on a unit whose pendulum the generator releases (FN 1.2 Hz,
  ZETA 0.5): refused at 4800 baud and with ARM set, naming what is missing;
  then at 38400 it gives FN and ZETA back (as pendulum_decay_test.py's
  bounds), puts the sentences back as they were, and the unit holds the
  values it set and saved;
- backup and restore: a unit's changed settings backed up, DEFAULTS,ALL,
  restored: GET,ALL gives back the backup's lines; a backup with a
  setting the unit does not have, or from another layout, refused whole
  with nothing sent; a new BAUD saved with the rest and the unit
  restarted at it. (The paths that fail, are declined or interrupted:
  tool_paths_test.py.)
"""
import json
import os
import re
import subprocess
import sys
import tempfile
import threading
import time
import tty
import unittest

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(os.path.dirname(HERE))
TOOL = os.path.join(ROOT, "tools", "compass-tool")

LIVE, REPLAY, DATA = sys.argv[1:4] if len(sys.argv) >= 4 else (
    os.path.join(ROOT, "build/host/bin/compass-live"), os.path.join(ROOT, "build/host/bin/compass-replay"),
    os.path.join(ROOT, "tests/data"))
del sys.argv[1:4]
KIT = os.path.join(DATA, "commissioning_kit.csv")
KIT_RX = os.path.join(DATA, "commissioning_kit.rx.csv")


def tool(*args, timeout=300):
    return subprocess.run([sys.executable, TOOL, *args], capture_output=True, text=True, timeout=timeout)


def checksum(body):
    x = 0
    for c in body:
        x ^= ord(c)
    return x


class Errors(unittest.TestCase):
    def test_no_such_port(self):
        p = tool("--port", "/dev/no-such-port", "info")
        self.assertEqual(p.returncode, 2, p.stderr)
        self.assertIn("no such port /dev/no-such-port", p.stderr)

    def test_a_port_where_nothing_talks(self):
        master, slave = os.openpty()
        tty.setraw(master)
        try:
            t0 = time.monotonic()
            p = tool("--port", os.ttyname(slave), "info")
            self.assertEqual(p.returncode, 3, p.stderr)
            self.assertIn("no valid sentence", p.stderr)
            self.assertLess(time.monotonic() - t0, 8.0)
        finally:
            os.close(master)
            os.close(slave)

    def test_a_talker_that_never_answers(self):
        master, slave = os.openpty()
        tty.setraw(master)
        stop = threading.Event()

        def talk():
            body = "HCHDG,100.0,,,,"
            while not stop.is_set():
                os.write(master, f"${body}*{checksum(body):02X}\r\n".encode())
                time.sleep(0.1)
        t = threading.Thread(target=talk, daemon=True)
        t.start()
        try:
            p = tool("--port", os.ttyname(slave), "send", "PKMZC,GET,DIP")
            self.assertEqual(p.returncode, 5, p.stderr)
            self.assertIn("no answer to $PKMZC,GET,DIP*44", p.stderr)
        finally:
            stop.set()
            t.join()
            os.close(master)
            os.close(slave)


class LiveUnit(unittest.TestCase):
    """compass-live on a blank unit (its EEPROM in a temporary file) playing
    a stream, its pty in cls.pty, for the class's tests in order."""

    @classmethod
    def start_live(cls, stream, *extra):
        cls.live = subprocess.Popen([LIVE, "--pty", "--seconds", "0", "--eeprom",
                                     os.path.join(cls.dir.name, "unit.eeprom"), *extra, stream],
                                    stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
        first = cls.live.stdout.readline()
        assert first.startswith("compass-live: pty "), first
        cls.pty = first.split()[-1]
        cls.started = time.monotonic()

    @classmethod
    def tearDownClass(cls):
        cls.live.terminate()
        cls.live.communicate(timeout=10)
        cls.dir.cleanup()


class OnCompassLive(LiveUnit):
    """One blank unit: calibrated through the tool, then read back."""

    @classmethod
    def setUpClass(cls):
        cls.dir = tempfile.TemporaryDirectory()
        cls.start_live(KIT, "--rx", KIT_RX)

    def test_1_calibrate_as_the_replay_does(self):
        png = os.path.join(self.dir.name, "card.png")
        p = tool("--port", self.pty, "calibrate", "--yes", "--png", png, "--timeout", "200")
        print(p.stdout)
        self.assertEqual(p.returncode, 0, p.stdout + p.stderr)
        finish = re.search(r"finish: \$PKMZR,CAL,(\w+),(\d+),", p.stdout)
        self.assertIsNotNone(finish, p.stdout)
        self.assertRegex(p.stdout, r"sectors 18/18")
        self.assertIn("deviation: $PKMZR,DEV,OK,", p.stdout)
        self.assertTrue(os.path.getsize(png) > 1000)
        self.assertIn("saved", p.stdout)
        # compass-replay on the same stream, the swing taken as a calibration.
        r = subprocess.run([REPLAY, "--calibrate-first-ms", "100000", "--rx", KIT_RX, KIT],
                           capture_output=True, text=True)
        self.assertEqual(r.returncode, 0, r.stderr)
        m = re.search(r"calibration (\w+): \d+ samples, (\d+) of 18 sectors", r.stderr)
        self.assertEqual((finish.group(1), finish.group(2)), (m.group(1), m.group(2)))
        # compass-live holds the stream's last row after its end: so does this
        # copy, for 18 s more, so that both headings have settled there.
        held = os.path.join(self.dir.name, "kit_held.csv")
        with open(KIT) as src:
            rows = src.read().splitlines()
        last = rows[-1].split(",")
        with open(held, "w") as dst:
            dst.write("\n".join(rows + [",".join(["130000"] + last[1:])]) + "\n")
        r = subprocess.run([REPLAY, "--calibrate-first-ms", "100000", "--rx", KIT_RX, held],
                           capture_output=True, text=True)
        self.assertEqual(r.returncode, 0, r.stderr)
        self.__class__.replay_heading = float(re.findall(r"\$HCHDG,([\d.]+),", r.stdout)[-1])

    def test_2_the_heading_after_it_is_the_replays(self):
        # Past the stream's end (112 s) and settled, as the held replay's last.
        time.sleep(max(0.0, self.started + 118.0 - time.monotonic()))
        import serial
        s = serial.Serial(self.pty, 4800, timeout=0.2)
        try:
            deadline, headings, buf = time.monotonic() + 3.0, [], b""
            while time.monotonic() < deadline:
                buf += s.read(4096)
            headings = [float(h) for h in re.findall(rb"\$HCHDG,([\d.]+),", buf)]
        finally:
            s.close()
        self.assertTrue(headings)
        # In tenths, as sent: within one.
        self.assertLessEqual(abs(round(headings[-1] * 10) - round(self.replay_heading * 10)), 1,
                             (headings[-5:], self.replay_heading))

    def test_3_info_reads_it_back(self):
        p = tool("--port", self.pty, "info")
        print(p.stdout)
        self.assertEqual(p.returncode, 0, p.stderr)
        self.assertRegex(p.stdout, r"calibration\s+CALIBRATED")
        self.assertRegex(p.stdout, r"line speed \(baud\)\s+4800")
        self.assertRegex(p.stdout, r"reset cause\s+POR")
        self.assertRegex(p.stdout, r"ALIGN \(deg\)\s+-?\d+\.\d")
        self.assertRegex(p.stdout, r"firmware, settings layout\s+\d+\.\d+\.\d+, layout \d+")
        # Calibrated and saved: 004 is clear; the kit's stream has ended and
        # held its last row, so the still pendulum raises 002 TILT FAULT.
        self.assertRegex(p.stdout, r"alarms active\s+(none|002 TILT FAULT \((not )?acknowledged\))\n")

    def test_4_a_refusal_is_shown(self):
        p = tool("--port", self.pty, "send", "PKMZC,GET,BOGUS")
        self.assertEqual(p.returncode, 4, p.stderr)
        self.assertIn("$PKMZR,ERR,NAME,UNKNOWN*", p.stderr)

    def test_5_record_at_4800_baud_says_what_it_needs(self):
        log = os.path.join(self.dir.name, "slow.log")
        p = tool("--port", self.pty, "record", log, "--seconds", "2")
        self.assertEqual(p.returncode, 4, p.stdout + p.stderr)
        self.assertIn("a recording needs 38400 baud", p.stderr)
        p = tool("--port", self.pty, "send", "PKMZC,GET,SENT,RAW")
        self.assertIn("$PKMZR,SENT,RAW,0*", p.stdout)  # as it was


class Pendulum(LiveUnit):
    """A bench unit: level, still, its pendulum held 10 deg off in roll and
    let go at 20 s of the stream (tools/streams/ship_motion.py)."""

    FN, ZETA, RELEASE_S = 1.2, 0.5, 20.0

    @classmethod
    def setUpClass(cls):
        cls.dir = tempfile.TemporaryDirectory()
        cfg = {"seed": 4, "duration_s": 50.0, "row_ms": 10, "pendulum": "dynamic", "pendulum_fn_hz": cls.FN,
               "pendulum_zeta": cls.ZETA, "pendulum_release": [cls.RELEASE_S, 0.0, 10.0], "pot_noise": 1.2,
               "heading0_deg": 40.0}
        scenario, stream = os.path.join(cls.dir.name, "release.json"), os.path.join(cls.dir.name, "release.csv")
        with open(scenario, "w") as f:
            json.dump(cfg, f)
        subprocess.run([sys.executable, os.path.join(ROOT, "tools", "streams", "ship_motion.py"), scenario, stream],
                       check=True)
        cls.start_live(stream)

    def test_the_release_test_through_the_tool(self):
        log = os.path.join(self.dir.name, "pendulum.log")
        # At 4800 baud: refused, saying so, with nothing changed.
        p = tool("--port", self.pty, "pendulum", "--seconds", "1", "--log", log)
        self.assertEqual(p.returncode, 7, p.stdout + p.stderr)
        self.assertIn("38400 baud (it is at 4800", p.stderr)
        p = tool("--port", self.pty, "send", "PKMZC,UNLOCK", "PKMZC,SET,ARM,Z,4.0", "PKMZC,SET,BAUD,38400",
                 "PKMZC,SAVE")
        self.assertEqual(p.returncode, 0, p.stderr)
        time.sleep(1.0)  # the save's words
        p = tool("--port", self.pty, "send", "PKMZC,UNLOCK", "PKMZC,REBOOT")
        self.assertEqual(p.returncode, 0, p.stderr)
        time.sleep(1.0)
        p = tool("--port", self.pty, "--baud", "38400", "pendulum", "--seconds", "1", "--log", log)
        self.assertEqual(p.returncode, 7, p.stdout + p.stderr)
        self.assertIn("ARM clear (it is 0.0,0.0,4.0 m", p.stderr)
        p = tool("--port", self.pty, "--baud", "38400", "send", "PKMZC,UNLOCK", "PKMZC,SET,ARM,Z,0.0")
        self.assertEqual(p.returncode, 0, p.stderr)
        self.assertLess(time.monotonic() - self.started, self.RELEASE_S - 4.0, "too slow to log the release")
        # The release at 20 s, logged from before it to 15 s after.
        p = tool("--port", self.pty, "--baud", "38400", "pendulum", "--seconds",
                 f"{self.RELEASE_S + 15.0 - (time.monotonic() - self.started):.0f}", "--yes", "--log", log)
        print(p.stdout)
        self.assertEqual(p.returncode, 0, p.stdout + p.stderr)
        m = re.search(r"FN ([\d.]+) Hz, ZETA ([\d.]+)", p.stdout)
        self.assertIsNotNone(m, p.stdout)
        fn, zeta = float(m.group(1)), float(m.group(2))
        self.assertAlmostEqual(fn, self.FN, delta=0.02 * self.FN)
        self.assertAlmostEqual(zeta, self.ZETA, delta=0.03)
        self.assertRegex(p.stdout, r"(?m)^roll: released")
        self.assertIn("sentences put back: HDT 1000, THS 1000, ROT 2000, XDR 0", p.stdout)
        self.assertIn("saved", p.stdout)
        with open(log) as f:
            self.assertGreater(sum(1 for ln in f if "XDR" in ln), 500)
        p = tool("--port", self.pty, "--baud", "38400", "send", "PKMZC,GET,SENT,XDR", "PKMZC,GET,SENT,HDT",
                 "PKMZC,GET,PEND,FN", "PKMZC,GET,PEND,ZETA")
        self.assertEqual(p.returncode, 0, p.stderr)
        self.assertIn(f"$PKMZR,SENT,XDR,0*", p.stdout)
        self.assertIn(f"$PKMZR,SENT,HDT,1000*", p.stdout)
        self.assertIn(f"PKMZR,PEND,FN,{fn:.2f}*", p.stdout)
        self.assertIn(f"PKMZR,PEND,ZETA,{zeta:.2f}*", p.stdout)


class BackupRestore(LiveUnit):
    """A blank unit on the kit's stream, some settings changed by hand."""

    CHANGES = ["PKMZC,SET,DIP,60.50", "PKMZC,SET,DEV,9,-2.5", "PKMZC,SET,VAR,-3.0", "PKMZC,SET,ARM,Z,4.0",
               "PKMZC,SET,SENT,HDT,2000", "PKMZC,SET,PEND,ZETA,0.55", "PKMZC,SET,FILTER,VHDG,4",
               "PKMZC,SET,CALDATA,120,-80,526348,-24787,506966", "PKMZC,SET,SENT,RAW,6000"]

    @classmethod
    def setUpClass(cls):
        cls.dir = tempfile.TemporaryDirectory()
        cls.start_live(KIT, "--rx", KIT_RX)

    def all_lines(self):
        p = tool("--port", self.pty, "backup", os.path.join(self.dir.name, "now.json"))
        self.assertEqual(p.returncode, 0, p.stderr)
        with open(os.path.join(self.dir.name, "now.json")) as f:
            return json.load(f)

    def restore_changed(self, record, name, change):
        """A copy of `record` whose answers go through `change` (answer ->
        answer), restored with --yes: the copy, and the tool's run."""
        changed = json.loads(json.dumps(record))
        changed["answers"] = [change(a) for a in changed["answers"]]
        path = os.path.join(self.dir.name, name + ".json")
        with open(path, "w") as f:
            json.dump(changed, f)
        return changed, tool("--port", self.pty, "restore", path, "--yes")

    def test_restore_sends_baud_first_and_restarts_the_unit_when_it_changes(self):
        # Last of the class (by name): it leaves the unit at 38400 baud.
        here = self.all_lines()
        self.assertIn("BAUD,4800", here["answers"])
        _, p = self.restore_changed(here, "fast", lambda a: "BAUD,38400" if a == "BAUD,4800" else a)
        self.assertEqual(p.returncode, 0, p.stdout + p.stderr)
        self.assertIn("the line is now at 38400 baud", p.stdout)
        self.assertIn("read back the same", p.stdout)
        p = tool("--port", self.pty, "--baud", "38400", "send", "PKMZC,GET,BAUD")
        self.assertEqual(p.returncode, 0, p.stderr)
        self.assertIn("$PKMZR,BAUD,38400", p.stdout)
        p = tool("--port", self.pty, "--baud", "38400", "send", "PKMZC,GET,RESET")
        self.assertIn("$PKMZR,RESET,SWR", p.stdout)  # restarted by the restore

    def test_backup_defaults_restore_gives_the_same_get_all(self):
        p = tool("--port", self.pty, "send", "PKMZC,UNLOCK", *self.CHANGES)
        self.assertEqual(p.returncode, 0, p.stderr)
        saved = os.path.join(self.dir.name, "unit.json")
        p = tool("--port", self.pty, "backup", saved)
        self.assertEqual(p.returncode, 0, p.stderr)
        self.assertIn(f"67 settings of firmware ", p.stdout)
        with open(saved) as f:
            record = json.load(f)
        self.assertEqual(len(record["answers"]), 67)
        self.assertRegex(record["time"], r"^\d{4}-\d\d-\d\dT\d\d:\d\d:\d\dZ$")
        for line in ("DIP,60.50", "DEV,9,-2.5", "VAR,-3.0,HAND", "ARM,Z,4.0", "SENT,HDT,2000", "PEND,ZETA,0.55",
                     "FILTER,VHDG,4", "CALDATA,120,-80,526348,-24787,506966", "SENT,RAW,6000"):
            self.assertIn(line, record["answers"])
        p = tool("--port", self.pty, "send", "PKMZC,UNLOCK", "PKMZC,DEFAULTS,ALL")
        self.assertEqual(p.returncode, 0, p.stderr)
        self.assertNotEqual(self.all_lines()["answers"], record["answers"])
        p = tool("--port", self.pty, "restore", saved, "--yes")
        print(p.stdout)
        self.assertEqual(p.returncode, 0, p.stdout + p.stderr)
        self.assertIn("67 settings restored", p.stdout)
        self.assertIn("saved", p.stdout)
        self.assertEqual(self.all_lines()["answers"], record["answers"])

    def test_a_backup_the_unit_cannot_take_is_refused_whole(self):
        good = self.all_lines()
        for name, change, words in (
                ("unknown", lambda r: r["answers"].append("GAIN,7"), "GAIN,7: the unit has no such setting"),
                ("layout", lambda r: r.update(layout=r["layout"] + 1), "is of settings layout"),
                ("garbled", None, "is not a backup")):
            path = os.path.join(self.dir.name, name + ".json")
            with open(path, "w") as f:
                if change is None:
                    f.write("{ not json")
                else:
                    bad = json.loads(json.dumps(good))
                    change(bad)
                    json.dump(bad, f)
            p = tool("--port", self.pty, "restore", path, "--yes")
            self.assertEqual(p.returncode, 9, p.stdout + p.stderr)
            self.assertIn(words, p.stderr)
            self.assertIn("not a backup" if change is None else "nothing sent", p.stderr)
        self.assertEqual(self.all_lines()["answers"], good["answers"])  # nothing changed

    def test_a_set_the_bandwidth_refuses_first_is_sent_again_after_the_rest(self):
        # At 4800 baud, HDM once a second beside the default HDT, THS and
        # ROT is more than 80 % of the line; the backup turns those three
        # off, but after HDM in GET,ALL's order.
        here = self.all_lines()
        self.assertIn("BAUD,4800", here["answers"])
        wanted = {"SENT,HDM": "SENT,HDM,1000", "SENT,HDT": "SENT,HDT,0", "SENT,THS": "SENT,THS,0",
                  "SENT,ROT": "SENT,ROT,0"}
        quiet, p = self.restore_changed(here, "quiet", lambda a: wanted.get(",".join(a.split(",")[:2]), a))
        order = [a for a in quiet["answers"] if a.startswith("SENT,")]
        self.assertLess(order.index("SENT,HDM,1000"), order.index("SENT,HDT,0"))
        self.assertEqual(p.returncode, 0, p.stdout + p.stderr)
        self.assertRegex(p.stdout, r"SET,SENT,HDM,1000\*..? -> \$PKMZR,ERR,SENT,BANDWIDTH\*..? for now: sent again")
        self.assertEqual(self.all_lines()["answers"], quiet["answers"])


if __name__ == "__main__":
    unittest.main(verbosity=2)

#!/usr/bin/env python3
"""Every compass-tool path that fails, is declined or is interrupted leaves
the unit locked and its saved settings as they were (ctest
Tool.EveryPathLeavesTheUnitSafe, issue 36 section 1), against compass-live's
pty, the real serial path, with no mock of the unit.

    tool_paths_test.py COMPASS_LIVE DATA_DIR

"Locked" is proven by a SET the unit refuses with LOCKED; "saved settings
as they were" by GET,ALL after a power cycle or REBOOT against GET,ALL
before. Each class starts its own unit.

- calibrate: --timeout with the swing short of 18 sectors (exit 6, aborted);
  Ctrl-C mid-swing (130); FINISH early by Enter, a refused verdict
  explained (6);
- pendulum: RAW every 20 ms is taken off for the test and put back; XDR
  refused beside HDG every 20 ms (exit 4, naming HDG), the sentences put
  back;
- restore: an incomplete file, a value out of range, a line twice (exit 9,
  nothing sent, in well under a second of the unit's time); a unit whose
  swing runs (9, nothing sent); another BAUD answered "n" (12: GET,ALL
  after the restart as before, the old line speed saved, the unit's own
  backup written first); a SET the unit refuses (4); Ctrl-C mid-restore
  (130);
- record: the port closing (11, the log kept); Ctrl-C (130, RAW put back);
  at 4800 baud refused (4);
- check-install without a unit: too short a recording (10, --from-s
  named only when given), the warnings for an uncalibrated unit and an
  untold ARM,X; neither --port nor --backup (2);
- info after an ACK: the alarm's text and "acknowledged", as its ALR says;
- send: a body without PKMZC (2, a hint), an ACK (0, its ALR), a decimal
  comma (4, "a decimal comma? write 3.0"), a value not a number;
- nmea-checksum '' (2).
"""
import json
import os
import pty
import re
import select
import shutil
import signal
import subprocess
import sys
import tempfile
import time
import unittest

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(os.path.dirname(HERE))
TOOL = os.path.join(ROOT, "tools", "compass-tool")

LIVE, DATA = sys.argv[1:3] if len(sys.argv) >= 3 else (
    os.path.join(ROOT, "build/host/bin/compass-live"), os.path.join(ROOT, "tests/data"))
del sys.argv[1:3]
KIT = os.path.join(DATA, "commissioning_kit.csv")
KIT_RX = os.path.join(DATA, "commissioning_kit.rx.csv")
LEVEL = os.path.join(DATA, "level_long.csv")


def tool(*args, timeout=120):
    return subprocess.run([TOOL, *args], capture_output=True, text=True, timeout=timeout)


def tool_answering(args, prompt, reply, timeout=120):
    """The tool with a terminal for its questions: `reply` typed when
    `prompt` appears. (returncode, stdout, stderr)."""
    master, slave = pty.openpty()
    p = subprocess.Popen([TOOL, *args], stdin=slave, stdout=subprocess.PIPE, stderr=subprocess.PIPE)
    os.close(slave)
    out, deadline, answered = b"", time.monotonic() + timeout, False
    try:
        while p.poll() is None and time.monotonic() < deadline:
            r, _, _ = select.select([p.stdout], [], [], 0.2)
            if r:
                out += os.read(p.stdout.fileno(), 4096)
            if not answered and prompt.encode() in out:
                os.write(master, reply.encode() + b"\n")
                answered = True
        rest, err = p.communicate(timeout=30)
    finally:
        os.close(master)
    return p.returncode, (out + rest).decode(), err.decode()


def interrupted(args, when, timeout=120):
    """The tool sent SIGINT once `when` appears on its stdout or stderr."""
    p = subprocess.Popen([TOOL, *args], stdout=subprocess.PIPE, stderr=subprocess.PIPE)
    out, err, deadline, sent = b"", b"", time.monotonic() + timeout, False
    while p.poll() is None and time.monotonic() < deadline:
        r, _, _ = select.select([p.stdout, p.stderr], [], [], 0.2)
        for f in r:
            data = os.read(f.fileno(), 4096)
            if f is p.stdout:
                out += data
            else:
                err += data
        if not sent and when.encode() in out + err:
            p.send_signal(signal.SIGINT)
            sent = True
    rest, rest_err = p.communicate(timeout=60)
    assert sent, (out + err).decode()
    return p.returncode, (out + rest).decode(), (err + rest_err).decode()


class Unit:
    """compass-live on an EEPROM file, its pty in .pty, at .baud."""

    def __init__(self, eeprom, stream=LEVEL, baud=4800, extra=(), seconds=0):
        self.p = subprocess.Popen([LIVE, "--pty", "--seconds", str(seconds), "--eeprom", eeprom, *extra, stream],
                                  stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
        first = self.p.stdout.readline()
        assert first.startswith("compass-live: pty "), first + self.p.stderr.read()
        self.pty, self.baud, self.started = first.split()[-1], baud, time.monotonic()

    def tool(self, *args, **kw):
        return tool("--port", self.pty, "--baud", str(self.baud), *args, **kw)

    def stop(self):
        if self.p.poll() is None:
            self.p.terminate()
        self.p.communicate(timeout=10)


def saved_at_38400(path, *changes):
    """An EEPROM image of a unit at 38400 baud with `changes` saved."""
    u = Unit(path)
    try:
        p = u.tool("send", "PKMZC,UNLOCK", "PKMZC,SET,BAUD,38400", *changes, "PKMZC,SAVE")
        assert p.returncode == 0, p.stdout + p.stderr
        time.sleep(1.5)  # the save's words
    finally:
        u.stop()


class Case(unittest.TestCase):
    unit = None

    @classmethod
    def setUpClass(cls):
        cls.dir = tempfile.TemporaryDirectory()

    @classmethod
    def tearDownClass(cls):
        if cls.unit is not None:
            cls.unit.stop()
        cls.dir.cleanup()

    def path(self, name):
        return os.path.join(self.dir.name, name)

    def assertLocked(self, unit=None):
        u = unit or self.unit
        p = u.tool("send", "PKMZC,GET,ALIGN")
        self.assertEqual(p.returncode, 0, p.stderr)
        align = re.search(r"ALIGN,(-?[\d.]+)\*", p.stdout).group(1)
        p = u.tool("send", f"PKMZC,SET,ALIGN,{align}")
        self.assertEqual(p.returncode, 4, p.stdout + p.stderr)
        self.assertIn("$PKMZR,ERR,ALIGN,LOCKED*", p.stderr)

    def get_all(self, unit=None):
        u = unit or self.unit
        path = self.path("now.json")
        p = u.tool("backup", path)
        self.assertEqual(p.returncode, 0, p.stdout + p.stderr)
        with open(path) as f:
            return json.load(f)


class Calibrate(Case):
    """A blank unit on the kit's swing."""

    @classmethod
    def setUpClass(cls):
        super().setUpClass()
        cls.unit = Unit(os.path.join(cls.dir.name, "unit.eeprom"), KIT, extra=("--rx", KIT_RX))

    def test_a_swing_short_of_18_sectors_by_the_timeout_is_aborted_and_locked(self):
        before = self.get_all()
        t0 = time.monotonic()
        p = self.unit.tool("calibrate", "--timeout", "6", "--yes", "--png", self.path("card.png"))
        self.assertEqual(p.returncode, 6, p.stdout + p.stderr)
        self.assertLess(time.monotonic() - t0, 20)
        self.assertRegex(p.stderr, r"the swing did not cover 18 sectors within 6 s \(\d+ covered\): aborted")
        self.assertIn("the swing aborted (CAL,ABORT)", p.stderr)
        self.assertIn("$PKMZR,CAL,NONE*", self.unit.tool("send", "PKMZC,GET,CAL").stdout)
        self.assertLocked()
        self.assertEqual(self.get_all()["answers"], before["answers"])

    def test_ctrl_c_mid_swing_aborts_it_and_locks(self):
        code, out, err = interrupted(["--port", self.unit.pty, "calibrate", "--yes", "--png", self.path("c.png")],
                                     "calibrating: turn steadily")
        self.assertEqual(code, 130, out + err)
        self.assertIn("the swing aborted (CAL,ABORT)", err)
        self.assertIn("$PKMZR,CAL,NONE*", self.unit.tool("send", "PKMZC,GET,CAL").stdout)
        self.assertLocked()

    def test_finished_early_a_refused_verdict_is_explained_and_locked(self):
        # Enter finishes the swing after a few seconds: too few sectors.
        master, slave = pty.openpty()
        p = subprocess.Popen([TOOL, "--port", self.unit.pty, "calibrate", "--png", self.path("e.png")], stdin=slave,
                             stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
        os.close(slave)
        time.sleep(4.0)
        os.write(master, b"\n")
        out, err = p.communicate(timeout=60)
        os.close(master)
        self.assertEqual(p.returncode, 6, out + err)
        self.assertRegex(out, r"finish: \$PKMZR,CAL,(FEWSAMPLES|COVERAGE),")
        self.assertRegex(err, r"the calibration was refused: CAL,(FEWSAMPLES,.*too few samples|COVERAGE,.*fewer "
                              r"than 17 of the 18 sectors)")
        self.assertIn("the unit keeps the calibration it had", err)
        self.assertLocked()


class Pendulum(Case):
    """A unit at 38400 baud, level and still."""

    @classmethod
    def setUpClass(cls):
        super().setUpClass()
        eeprom = os.path.join(cls.dir.name, "unit.eeprom")
        saved_at_38400(eeprom)
        cls.unit = Unit(eeprom, baud=38400)
        p = cls.unit.tool("send", "PKMZC,UNLOCK", "PKMZC,SET,SENT,RAW,20", "PKMZC,SAVE", "PKMZC,LOCK")
        assert p.returncode == 0, p.stdout + p.stderr
        time.sleep(1.5)  # the save's words

    def test_raw_every_20_ms_is_taken_off_for_the_test_and_put_back(self):
        # No release in a still unit's log: the fit refuses (8), after the
        # sentences, RAW among them, are put back.
        p = self.unit.tool("pendulum", "--seconds", "3", "--yes", "--log", self.path("p.log"))
        self.assertEqual(p.returncode, 8, p.stdout + p.stderr)
        self.assertIn("RAW off during the test (it was every 20 ms)", p.stdout)
        self.assertIn("sentences put back: RAW 20, HDT 1000, THS 1000, ROT 2000, XDR 0", p.stdout)
        self.assertIn("the log cannot give FN and ZETA", p.stderr)
        q = self.unit.tool("send", "PKMZC,GET,SENT,RAW", "PKMZC,GET,SENT,XDR")
        self.assertIn("$PKMZR,SENT,RAW,20*", q.stdout)
        self.assertIn("$PKMZR,SENT,XDR,0*", q.stdout)
        self.assertLocked()

    def test_xdr_refused_beside_a_fast_hdg_names_it_and_puts_the_sentences_back(self):
        p = self.unit.tool("send", "PKMZC,UNLOCK", "PKMZC,SET,SENT,RAW,0", "PKMZC,SET,SENT,HDG,20")
        self.assertEqual(p.returncode, 0, p.stderr)
        try:
            p = self.unit.tool("pendulum", "--seconds", "3", "--yes", "--log", self.path("q.log"))
            self.assertEqual(p.returncode, 4, p.stdout + p.stderr)
            self.assertRegex(p.stderr, r"the unit refused XDR every 20 ms: \$PKMZR,ERR,SENT,BANDWIDTH\*..: it does not "
                                       r"fit the line at 38400 baud beside HDG every 20 ms")
            self.assertIn("sentences put back: HDT 1000, THS 1000, ROT 2000", p.stdout)
            q = self.unit.tool("send", "PKMZC,GET,SENT,HDT", "PKMZC,GET,SENT,ROT")
            self.assertIn("$PKMZR,SENT,HDT,1000*", q.stdout)
            self.assertIn("$PKMZR,SENT,ROT,2000*", q.stdout)
            self.assertLocked()
        finally:
            self.unit.tool("send", "PKMZC,UNLOCK", "PKMZC,SET,SENT,HDG,100", "PKMZC,SET,SENT,RAW,20", "PKMZC,LOCK")


class Restore(Case):
    """A unit at 38400 baud with settings of its own saved; a backup of it
    changed in one way or another."""

    @classmethod
    def setUpClass(cls):
        super().setUpClass()
        eeprom = os.path.join(cls.dir.name, "unit.eeprom")
        saved_at_38400(eeprom, "PKMZC,SET,DIP,61.00", "PKMZC,SET,ARM,Z,3.0", "PKMZC,SET,DEV,4,1.5")
        cls.unit = Unit(eeprom, baud=38400)

    def setUp(self):
        self.before = self.get_all()

    def changed(self, name, change):
        record = json.loads(json.dumps(self.before))
        record["answers"] = [a for a in (change(a) for a in record["answers"]) if a is not None]
        path = self.path(name + ".json")
        with open(path, "w") as f:
            json.dump(record, f)
        return path

    def assertAsBefore(self):
        self.assertEqual(self.get_all()["answers"], self.before["answers"])
        self.assertLocked()

    def test_a_file_incomplete_out_of_range_or_doubled_is_refused_before_anything_is_sent(self):
        for name, change, words in (
                ("incomplete", lambda a: None if a.startswith("ROTDAMP,") else a, "ROTDAMP missing"),
                ("range", lambda a: "DIP,95.00" if a.startswith("DIP,") else a,
                 "DIP,95.00: out of DIP's range or form (-80.00..80.00)"),
                ("comma", lambda a: "ALIGN,3,0" if a.startswith("ALIGN,") else a, "ALIGN,3,0: a decimal comma? write ALIGN,3.0"),
                ("twice", lambda a: a, "ARM,Z twice")):
            path = self.changed(name, change)
            if name == "twice":
                with open(path) as f:
                    r = json.load(f)
                r["answers"].append("ARM,Z,4.0")
                with open(path, "w") as f:
                    json.dump(r, f)
            t0 = time.monotonic()
            p = self.unit.tool("restore", path, "--yes")
            self.assertEqual(p.returncode, 9, p.stdout + p.stderr)
            self.assertIn(words, p.stderr)
            self.assertIn("refused, nothing sent", p.stderr)
            self.assertLess(time.monotonic() - t0, 3.0)
            self.assertFalse([f for f in os.listdir(self.dir.name) if name + ".before-" in f])  # no backup taken
        self.assertAsBefore()

    def test_a_unit_whose_swing_runs_is_refused_with_nothing_sent(self):
        p = self.unit.tool("send", "PKMZC,UNLOCK", "PKMZC,CAL,START")
        self.assertEqual(p.returncode, 0, p.stderr)
        try:
            p = self.unit.tool("restore", self.changed("same", lambda a: a), "--yes")
            self.assertEqual(p.returncode, 9, p.stdout + p.stderr)
            self.assertIn("the unit is calibrating (a swing is running)", p.stderr)
            self.assertIn("$PKMZR,CAL,RUNNING*", self.unit.tool("send", "PKMZC,GET,CAL").stdout)  # as it was
        finally:
            p = self.unit.tool("send", "PKMZC,CAL,ABORT", "PKMZC,LOCK")
            self.assertEqual(p.returncode, 0, p.stderr)
        self.assertAsBefore()

    def test_another_line_speed_answered_no_saves_nothing(self):
        path = self.changed("slow", lambda a: "BAUD,4800" if a == "BAUD,38400" else
                            ("DIP,55.00" if a.startswith("DIP,") else a))
        keep = self.path("slow.kept.json")
        code, out, err = tool_answering(["--port", self.unit.pty, "--baud", "38400", "restore", path, "--keep", keep],
                                        "[y/N]", "n")
        self.assertEqual(code, 12, out + err)
        self.assertIn(f"the unit's own settings first: {keep}", out)
        self.assertIn("the line goes to 4800 baud (from 38400) at the restart?", out)
        self.assertIn("not saved: restarting the unit on its saved settings (REBOOT)", err)
        self.assertIn("the unit is back on its saved settings: GET,ALL as before (67 lines)", err)
        with open(keep) as f:
            self.assertEqual(json.load(f)["answers"], self.before["answers"])
        # At 38400 still: the old speed is the one saved.
        self.assertIn("$PKMZR,RESET,SWR*", self.unit.tool("send", "PKMZC,GET,RESET").stdout)
        self.assertAsBefore()

    def test_a_set_the_unit_refuses_stops_it_and_restarts_the_unit(self):
        # HDG never off: in the table's range 0..60000, refused by the unit.
        path = self.changed("hdgoff", lambda a: "SENT,HDG,0" if a.startswith("SENT,HDG,") else
                            ("ARM,Z,7.0" if a.startswith("ARM,Z,") else a))
        p = self.unit.tool("restore", path, "--yes")
        self.assertEqual(p.returncode, 4, p.stdout + p.stderr)
        self.assertRegex(p.stderr, r"stopped at the first refusal: \$PKMZC,SET,SENT,HDG,0\*..? -> "
                                   r"\$PKMZR,ERR,SENT,RANGE")
        self.assertIn("the unit is back on its saved settings: GET,ALL as before", p.stderr)
        self.assertNotIn("saved\n", p.stdout)
        self.assertAsBefore()

    def test_ctrl_c_mid_restore_restarts_the_unit_on_its_saved_settings(self):
        path = self.changed("mid", lambda a: "DIP,40.00" if a.startswith("DIP,") else a)
        code, out, err = interrupted(["--port", self.unit.pty, "--baud", "38400", "restore", path, "--yes"],
                                     "restoring 20/")
        self.assertEqual(code, 130, out + err)
        self.assertIn("interrupted", err)
        self.assertIn("the unit is back on its saved settings: GET,ALL as before", err)
        self.assertNotIn("saved\n", out)
        self.assertAsBefore()


class Record(Case):
    """Units at 38400 baud (RAW every 20 ms fits), and one at 4800."""

    @classmethod
    def setUpClass(cls):
        super().setUpClass()
        cls.fast = os.path.join(cls.dir.name, "fast.eeprom")
        saved_at_38400(cls.fast)

    def test_the_port_closing_keeps_the_log_and_says_so(self):
        u = Unit(self.fast, baud=38400, seconds=6)  # compass-live ends after 6 s
        try:
            log = self.path("closed.log")
            p = u.tool("record", log, timeout=60)
            self.assertEqual(p.returncode, 11, p.stdout + p.stderr)
            self.assertNotIn("Traceback", p.stderr)
            self.assertIn("closed", p.stderr)
            self.assertIn("the recording ends there", p.stderr)
            self.assertRegex(p.stdout, r"\d+ lines to .*: \d+ RAW, 0 seq lost \(ended by the port closing\)")
            with open(log) as f:
                rows = f.read().splitlines()
            self.assertEqual(rows[0], "t_ms,line")
            self.assertGreater(sum(",$PKMZD," in r for r in rows), 100)
        finally:
            u.stop()
        # The saved RAW period was never changed: the next start has it off.
        u = Unit(self.fast, baud=38400)
        try:
            self.assertIn("$PKMZR,SENT,RAW,0*", u.tool("send", "PKMZC,GET,SENT,RAW").stdout)
        finally:
            u.stop()

    def test_ctrl_c_stops_it_puts_raw_back_and_locks(self):
        u = Unit(self.fast, baud=38400)
        try:
            log = self.path("stopped.log")
            code, out, err = interrupted(["--port", u.pty, "--baud", "38400", "record", log], "RAW every 20 ms")
            self.assertEqual(code, 130, out + err)
            self.assertIn("(ended by Ctrl-C)", out)
            self.assertIn("RAW put back to 0 ms", err)
            self.assertIn("$PKMZR,SENT,RAW,0*", u.tool("send", "PKMZC,GET,SENT,RAW").stdout)
            self.assertLocked(u)
        finally:
            u.stop()

    def test_at_4800_baud_it_is_refused_and_locked(self):
        u = Unit(self.path("slow.eeprom"))
        try:
            p = u.tool("record", self.path("slow.log"), "--seconds", "2")
            self.assertEqual(p.returncode, 4, p.stdout + p.stderr)
            self.assertIn("a recording needs 38400 baud", p.stderr)
            self.assertIn("$PKMZR,SENT,RAW,0*", u.tool("send", "PKMZC,GET,SENT,RAW").stdout)
            self.assertLocked(u)
        finally:
            u.stop()

    def test_check_install_needs_no_unit_and_says_what_it_cannot_do(self):
        # A short recording of an uncalibrated unit with ARM,X untold.
        u = Unit(self.fast, baud=38400)
        try:
            log = self.path("short.log")
            p = u.tool("record", log, "--seconds", "4")
            self.assertEqual(p.returncode, 0, p.stdout + p.stderr)
            backup = self.path("unit.json")
            self.assertEqual(u.tool("backup", backup).returncode, 0)
        finally:
            u.stop()
        p = tool("check-install", log, "--setting", "ARM,Z", "--values", "6:10:1", "--backup", backup)
        self.assertEqual(p.returncode, 10, p.stdout + p.stderr)
        self.assertRegex(p.stderr, r"the recording holds [\d.]+ s: the check scores whole 30 s windows")
        self.assertNotIn("--from-s", p.stderr)
        self.assertIn("warning: the unit was not calibrated (CALDATA,NONE in its settings)", p.stderr)
        self.assertIn("warning: ARM,X is 0.0, not told", p.stderr)
        p = tool("check-install", log, "--setting", "ARM,Z", "--values", "6:10:1", "--backup", backup,
                 "--from-s", "2")
        self.assertEqual(p.returncode, 10, p.stdout + p.stderr)
        self.assertRegex(p.stderr, r"the recording holds [\d.]+ s after --from-s 2:")
        p = tool("check-install", log, "--setting", "ARM,Z", "--values", "6:10:1")
        self.assertEqual(p.returncode, 2, p.stdout + p.stderr)
        self.assertIn("check-install needs --port DEVICE (or --backup FILE", p.stderr)


class InfoAndSend(Case):
    """A blank unit: 004 NOT CALIBRATED active."""

    @classmethod
    def setUpClass(cls):
        super().setUpClass()
        cls.unit = Unit(os.path.join(cls.dir.name, "unit.eeprom"))

    def test_1_an_ack_has_no_answer_and_that_is_not_an_error(self):
        p = self.unit.tool("send", "HCACK,004")
        self.assertEqual(p.returncode, 0, p.stdout + p.stderr)
        self.assertRegex(p.stdout, r"\$HCACK,004\*..? -> \(an ACK has no answer\) \$HCALR,[^,]*,004,A,A,NOT "
                                   r"CALIBRATED\*..: 004 NOT CALIBRATED \(acknowledged\)")

    def test_2_info_shows_the_alarm_as_its_alr_says(self):
        p = self.unit.tool("info", timeout=90)
        self.assertEqual(p.returncode, 0, p.stdout + p.stderr)
        self.assertRegex(p.stdout, r"alarms active\s+004 NOT CALIBRATED \(acknowledged\)\n")

    def test_3_a_body_without_pkmzc_gets_a_hint(self):
        p = self.unit.tool("send", "GET,DIP")
        self.assertEqual(p.returncode, 2, p.stdout + p.stderr)
        self.assertIn("a command starts PKMZC, (did you mean PKMZC,GET,DIP?)", p.stderr)
        self.assertIn("nothing sent", p.stderr)

    def test_4_a_decimal_comma_and_a_value_not_a_number_are_named(self):
        p = self.unit.tool("send", "PKMZC,UNLOCK", "PKMZC,SET,ALIGN,3,0")
        self.assertEqual(p.returncode, 4, p.stdout + p.stderr)
        self.assertIn("$PKMZR,ERR,FIELDS,TOOMANY*", p.stderr)
        self.assertIn("a decimal comma? A comma separates fields: write 3.0", p.stderr)
        self.assertLocked()  # a refusal locks what the tool unlocked
        p = self.unit.tool("send", "PKMZC,UNLOCK", "PKMZC,SET,DIP,north")
        self.assertEqual(p.returncode, 4, p.stdout + p.stderr)
        self.assertIn("$PKMZR,ERR,VALUE,RANGE*", p.stderr)
        self.assertIn("'north' is not a number: DIP is -80.00..80.00", p.stderr)
        self.assertLocked()

    def test_5_nmea_checksum_refuses_an_empty_body(self):
        p = subprocess.run([os.path.join(ROOT, "tools", "nmea-checksum"), ""], capture_output=True, text=True)
        self.assertEqual(p.returncode, 2, p.stdout)
        self.assertEqual(p.stdout, "")
        self.assertIn("empty", p.stderr)


if __name__ == "__main__":
    unittest.main(verbosity=2)

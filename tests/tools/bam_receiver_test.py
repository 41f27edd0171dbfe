#!/usr/bin/env python3
"""Unit tests of the BAM receiver (tools/bam/bam_receiver.py) on sentences
written by hand from the layouts of docs/alerts.md: each field's format,
its null rules and the state machine, good sentences and each way of
breaking them."""
import os
import sys
import unittest

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.path.join(HERE, "..", "..", "tools", "bam"))
import bam_receiver as bam  # noqa: E402


def s(body):
    """A sentence from its body, the checksum worked out here."""
    x = 0
    for c in body:
        x ^= ord(c)
    return f"${body}*{x:02X}"


HDG = s("HCHDG,123.4,,,0.0,E")
HDG_NULL = s("HCHDG,,,,0.0,E")


def alf(state, rev, esc=0, prio="W", ident=10001, text="SENSOR LOST", seq=0, time="120000.00", cat="B"):
    return s(f"HCALF,1,1,{seq},{time},{cat},{prio},{state},KMZ,{ident},1,{rev},{esc},{text}")


HBT = s("HCHBT,60,A,0")


def run(lines, acns=(), known=None):
    """A capture that begins with an HBT, as the unit's does with BAM on."""
    return bam.follow([HBT] + list(lines), acns, 100, known)


def violations_of(line):
    rx = bam.Receiver()
    rx.feed(HBT)
    rx.feed(line)
    rx.finish()
    return rx.violations


class Framing(unittest.TestCase):
    def test_good_alf_has_no_violation(self):
        self.assertEqual(violations_of(alf("V", 1)), [])

    def test_checksum(self):
        line = alf("V", 1)
        bad = line[:-2] + ("00" if line[-2:] != "00" else "01")
        self.assertTrue(any("checksum" in v for v in violations_of(bad)))

    def test_lower_case_checksum_is_refused(self):
        line = s("HCALF,1,1,0,,B,W,V,KMZ,10001,1,1,0,SENSOR LOST")
        if line[-2:].upper() == line[-2:].lower():
            line = s("HCALF,1,1,0,,B,W,V,KMZ,10001,1,2,0,SENSOR LOST")
        self.assertTrue(violations_of(line[:-2] + line[-2:].lower()))

    def test_longer_than_82_characters(self):
        line = s("HCALC,01,01,00,5" + ",KMZ,10001,1,99" * 5)
        self.assertTrue(any("over 82" in v for v in violations_of(line)))

    def test_exactly_82_with_cr_lf_passes(self):
        line = s("HCALC,01,01,00,4" + ",KMZ,10001,1,99" * 4)
        self.assertEqual(len(line) + 2, 82)
        rx = bam.Receiver()
        rx.feed(line)
        self.assertFalse(any("over 82" in v for v in rx.violations))

    def test_reserved_character_in_text(self):
        self.assertTrue(violations_of(alf("V", 1, text="HDG^ACCURACY")))


class AlfFields(unittest.TestCase):
    def bad(self, body, word):
        vs = violations_of(s(body))
        self.assertTrue(any(word in v for v in vs), f"{body}: {vs}")

    def test_field_count(self):
        self.bad("HCALF,1,1,0,120000.00,B,W,V,KMZ,10001,1,1,SENSOR LOST", "fields")

    def test_sentence_count_and_number(self):
        self.bad("HCALF,3,1,0,120000.00,B,W,V,KMZ,10001,1,1,0,SENSOR LOST", "ALF sentences")
        self.bad("HCALF,1,2,0,,,,,KMZ,10001,1,1,0,DESCRIPTION", "sentence number")

    def test_message_identifier_is_one_digit(self):
        self.bad("HCALF,1,1,10,120000.00,B,W,V,KMZ,10001,1,1,0,SENSOR LOST", "message identifier")

    def test_time(self):
        self.bad("HCALF,1,1,0,246000.00,B,W,V,KMZ,10001,1,1,0,SENSOR LOST", "time")
        self.bad("HCALF,1,1,0,12:00:00,B,W,V,KMZ,10001,1,1,0,SENSOR LOST", "time")
        self.assertEqual(violations_of(s("HCALF,1,1,0,,B,W,V,KMZ,10001,1,1,0,SENSOR LOST")), [])  # null time

    def test_category_priority_state_letters(self):
        self.bad("HCALF,1,1,0,,D,W,V,KMZ,10001,1,1,0,SENSOR LOST", "category")
        self.bad("HCALF,1,1,0,,B,X,V,KMZ,10001,1,1,0,SENSOR LOST", "priority")
        self.bad("HCALF,1,1,0,,B,W,Z,KMZ,10001,1,1,0,SENSOR LOST", "state")
        self.bad("HCALF,1,1,0,,,W,V,KMZ,10001,1,1,0,SENSOR LOST", "category")

    def test_second_sentence_nulls(self):
        first = s("HCALF,2,1,0,120000.00,B,W,V,KMZ,10001,1,1,0,SENSOR LOST")
        good = s("HCALF,2,2,0,,,,,KMZ,10001,1,1,0,NO HEADING FROM FRONT END")
        bad = s("HCALF,2,2,0,120000.00,,,,KMZ,10001,1,1,0,NO HEADING FROM FRONT END")
        rx = bam.Receiver()
        rx.feed(HBT)
        for line in (first, good):
            rx.feed(line)
        self.assertEqual(rx.finish(), [])
        rx = bam.Receiver()
        rx.feed(HBT)
        for line in (first, bad):
            rx.feed(line)
        self.assertTrue(any("must be null" in v for v in rx.finish()))

    def test_missing_second_sentence(self):
        rx = bam.Receiver()
        rx.feed(s("HCALF,2,1,0,120000.00,B,W,V,KMZ,10001,1,1,0,SENSOR LOST"))
        rx.feed(HDG)
        self.assertTrue(any("second sentence" in v for v in rx.finish()))

    def test_identifier_mnemonic_instance(self):
        self.bad("HCALF,1,1,0,,B,W,V,KMZ,999,1,1,0,SENSOR LOST", "proprietary")
        self.bad("HCALF,1,1,0,,B,W,V,KM,10001,1,1,0,SENSOR LOST", "mnemonic")
        self.bad("HCALF,1,1,0,,B,W,V,KMZ,10001,0,1,0,SENSOR LOST", "instance")
        self.bad("HCALF,1,1,0,,B,W,V,KMZ,10000000,1,1,0,SENSOR LOST", "identifier")
        # A standardized alert: null mnemonic, an identifier below 10000, null instance.
        self.assertEqual(violations_of(s("HCALF,1,1,0,,B,W,V,,3015,,1,0,HEADING LOST")), [])

    def test_counters(self):
        self.bad("HCALF,1,1,0,,B,W,V,KMZ,10001,1,0,0,SENSOR LOST", "revision")
        self.bad("HCALF,1,1,0,,B,W,V,KMZ,10001,1,100,0,SENSOR LOST", "revision")
        self.bad("HCALF,1,1,0,,B,W,V,KMZ,10001,1,1,10,SENSOR LOST", "escalation")

    def test_title(self):
        self.bad("HCALF,1,1,0,,B,W,V,KMZ,10001,1,1,0,", "title")
        self.bad("HCALF,1,1,0,,B,W,V,KMZ,10001,1,1,0,SEVENTEEN CHARSXX", "title")


class OtherSentences(unittest.TestCase):
    def test_alc_layouts(self):
        self.assertEqual(violations_of(s("HCALC,01,01,00,0")), [])
        self.assertTrue(violations_of(s("HCALC,1,1,0,0")))          # two digits each
        self.assertTrue(any("entry fields" in v for v in violations_of(s("HCALC,01,01,00,2,KMZ,10001,1,3"))))
        self.assertTrue(any("revision" in v for v in violations_of(s("HCALC,01,01,00,1,KMZ,10001,1,0"))))

    def test_arc_layout(self):
        self.assertEqual(violations_of(s("HCARC,,KMZ,10004,1,A")), [])
        self.assertEqual(violations_of(s("HCARC,120001.50,KMZ,10004,1,S")), [])
        self.assertTrue(any("refused command" in v for v in violations_of(s("HCARC,,KMZ,10004,1,X"))))
        self.assertTrue(any("fields" in v for v in violations_of(s("HCARC,,KMZ,10004,A"))))

    def test_hbt_layout_and_sequence(self):
        rx = bam.Receiver()
        rx.feed(HDG)
        for k in range(12):  # 0..9, then 0, 1: a wrap
            for _ in range(600):
                rx.feed(HDG)
            rx.feed(s(f"HCHBT,60,A,{k % 10}"))
        self.assertEqual(rx.finish(), [])
        rx.feed(s("HCHBT,60,A,5"))
        self.assertTrue(any("HBT sequence" in v for v in rx.violations))

    def test_hbt_timing_and_status(self):
        rx = bam.Receiver()
        rx.feed(HDG)
        rx.feed(s("HCHBT,60,A,0"))
        for _ in range(300):
            rx.feed(HDG)
        rx.feed(s("HCHBT,60,A,1"))  # 30 s after, not 60
        self.assertTrue(any("not every 60000" in v for v in rx.violations))
        rx = bam.Receiver()
        rx.feed(HDG_NULL)
        rx.feed(s("HCHBT,60,A,0"))  # A while the heading is null
        self.assertTrue(any("status A" in v for v in rx.violations))
        rx = bam.Receiver()
        rx.feed(s("HCHBT,,A,0"))
        self.assertTrue(any("interval" in v for v in rx.violations))


class PeriodicSentencesStop(unittest.TestCase):
    def test_alc_and_hbt_must_go_on(self):
        rx = bam.Receiver()
        rx.feed(HDG)
        rx.feed(s("HCALC,01,01,00,0"))
        rx.feed(s("HCHBT,60,A,0"))
        for _ in range(400):  # 40 s: ALC overdue, HBT not yet
            rx.feed(HDG)
        vs = rx.finish()
        self.assertTrue(any("no ALC" in v for v in vs))
        self.assertFalse(any("no HBT" in v for v in vs))

    def test_bam_without_hbt(self):
        rx = bam.Receiver()
        rx.feed(alf("V", 1))
        rx.feed(s("HCALC,01,01,00,1,KMZ,10001,1,1"))
        self.assertTrue(any("no HBT" in v for v in rx.finish()))

class StateMachine(unittest.TestCase):
    def test_a_warnings_whole_life(self):
        lines = [HDG, alf("V", 1, seq=0), HDG, alf("S", 2, seq=1), HDG, alf("V", 3, esc=1, seq=2),
                 HDG, alf("A", 4, esc=1, seq=3), HDG, alf("N", 5, esc=1, seq=4)]
        rx = run(lines)
        self.assertEqual(rx.violations, [])
        self.assertEqual([e for _, _, e in rx.events],
                         ["raised", "silenced", "escalated", "acknowledged", "cleared"])

    def test_rectified_then_acknowledged(self):
        rx = run([alf("V", 1, seq=0), alf("U", 2, seq=1), alf("N", 3, seq=2)])
        self.assertEqual(rx.violations, [])
        self.assertEqual([e for _, _, e in rx.events], ["raised", "rectified", "cleared"])

    def test_a_caution_is_active_or_normal(self):
        c = dict(prio="C", ident=10005, text="HDG ACCURACY")
        self.assertEqual(run([alf("A", 1, seq=0, **c), alf("N", 2, seq=1, **c)]).violations, [])
        self.assertTrue(run([alf("V", 1, seq=0, **c)]).violations)
        self.assertTrue(run([alf("A", 1, seq=0, **c), alf("S", 2, seq=1, **c)]).violations)

    def test_revision_must_step_by_one(self):
        rx = run([alf("V", 1, seq=0), alf("A", 3, seq=1)])
        self.assertTrue(any("revision 3, expected 2" in v for v in rx.violations))

    def test_revision_wraps_from_99_to_1(self):
        rx = run([alf("V", 98, seq=0), alf("S", 99, seq=1), alf("A", 1, seq=2)])
        self.assertFalse(any("revision" in v for v in rx.violations[1:]), rx.violations)

    def test_illegal_change(self):
        rx = run([alf("V", 1, seq=0), alf("N", 2, seq=1)])  # unacknowledged straight to normal
        self.assertTrue(any("not a change" in v for v in rx.violations))

    def test_raised_with_an_escalation_count(self):
        self.assertTrue(any("escalation" in v for v in run([alf("V", 1, esc=2)]).violations))

    def test_message_identifiers_in_order(self):
        rx = run([alf("V", 1, seq=0), alf("S", 2, seq=5)])
        self.assertTrue(any("message identifier" in v for v in rx.violations))

    def test_an_unchanged_repeat_is_not_a_change(self):
        rx = run([alf("V", 1, seq=0), alf("V", 1, seq=1)])
        self.assertEqual(rx.violations, [])
        self.assertEqual(rx.events[-1][2], "repeated")

    def test_alc_against_the_alerts(self):
        active = alf("V", 1, seq=0)
        self.assertEqual(run([active, s("HCALC,01,01,00,1,KMZ,10001,1,1")]).violations, [])
        stale = run([active, alf("S", 2, seq=1), s("HCALC,01,01,00,1,KMZ,10001,1,1")])
        self.assertTrue(any("revision 1" in v for v in stale.violations))
        missing = run([active, s("HCALC,01,01,00,0")])
        self.assertTrue(any("revision None" in v for v in missing.violations))
        normal = run([active, alf("U", 2, seq=1), alf("N", 3, seq=2), s("HCALC,01,01,00,1,KMZ,10001,1,3")])
        self.assertTrue(any("which is normal" in v for v in normal.violations))

    def test_alc_in_two_sentences(self):
        lines = [alf("V", 1, seq=0, ident=10001), alf("V", 1, seq=1, ident=10002, text="TILT FAULT"),
                 s("HCALC,02,01,07,1,KMZ,10001,1,1"), s("HCALC,02,02,07,1,KMZ,10002,1,1")]
        self.assertEqual(run(lines).violations, [])
        broken = lines[:3] + [s("HCALC,02,02,08,1,KMZ,10002,1,1")]
        self.assertTrue(run(broken).violations)

    def test_alc_period(self):
        lines = [HDG, s("HCALC,01,01,00,0")] + [HDG] * 300 + [s("HCALC,01,01,01,0")]
        self.assertEqual(run(lines).violations, [])
        lines = [HDG, s("HCALC,01,01,00,0")] + [HDG] * 200 + [s("HCALC,01,01,01,0")]
        self.assertTrue(any("not every 30000" in v for v in run(lines).violations))


class AlertCommands(unittest.TestCase):
    KNOWN = bam.UNIT_ALERTS

    def outcome(self, state, prio, command, key=("KMZ", 10001, 1)):
        a = bam.Alert(("KMZ", 10001, 1), "B", prio, "SENSOR LOST")
        a.state = state
        return bam.expected_outcome(a, key, command, self.KNOWN)

    def test_warning_commands(self):
        self.assertEqual(self.outcome("V", "W", "A"), "A")
        self.assertEqual(self.outcome("V", "W", "S"), "S")
        self.assertEqual(self.outcome("V", "W", "O"), "O")
        self.assertEqual(self.outcome("V", "W", "Q"), "repeat")
        self.assertEqual(self.outcome("S", "W", "A"), "A")
        self.assertEqual(self.outcome("U", "W", "A"), "N")
        self.assertEqual(self.outcome("S", "W", "S"), "refused")
        self.assertEqual(self.outcome("N", "W", "A"), "refused")

    def test_caution_commands(self):
        for command in "ASO":
            self.assertEqual(self.outcome("A", "C", command), "refused")
        self.assertEqual(self.outcome("A", "C", "Q"), "repeat")

    def test_unknown_identifier_or_instance(self):
        self.assertEqual(self.outcome("V", "W", "A", ("KMZ", 10001, 2)), "refused")
        self.assertEqual(self.outcome("V", "W", "A", ("KMZ", 10009, 1)), "refused")
        self.assertEqual(self.outcome("V", "W", "A", ("FEC", 10001, 1)), "ignored")
        self.assertEqual(self.outcome("V", "W", "A", (None, 3015, None)), "ignored")

    def test_malformed_acns_are_ignored(self):
        for body in ("CAACN,256100.00,KMZ,10001,1,A,C",   # hour 25
                     "CAACN,12:00:00,KMZ,10001,1,A,C",
                     "CAACN,,KMZ,10001,1,X,C",            # no such command
                     "CAACN,,KMZ,10001,1,A,",             # no status flag: not a command
                     "CAACN,,KMZ,10001,1,A"):             # a field short
            _, _, fields = bam.split_sentence(s(body))
            self.assertIsNone(bam.parse_acn(fields), body)
        _, _, fields = bam.split_sentence(s("CAACN,120030.00,KMZ,10001,1,A,C"))
        self.assertEqual(bam.parse_acn(fields)["key"], ("KMZ", 10001, 1))

    def test_follow_judges_each_acn(self):
        raised = alf("V", 1, seq=0)
        ack = (150, s("CAACN,,KMZ,10001,1,A,C"), {"time": None, "key": ("KMZ", 10001, 1), "command": "A"})
        # accepted: the ALF that follows reads A
        rx = run([HDG, raised, HDG, HDG, alf("A", 2, seq=1)] + [HDG] * 20, [ack])
        self.assertEqual(rx.violations, [])
        # not acted on
        rx = run([HDG, raised] + [HDG] * 20, [ack])
        self.assertTrue(any("state A" in v for v in rx.violations))
        # refused although the state machine allows it
        rx = run([HDG, raised, HDG, HDG, s("HCARC,,KMZ,10001,1,A")] + [HDG] * 20, [ack])
        self.assertTrue(any("refused, but" in v for v in rx.violations))
        # a caution's acknowledgement must be refused
        c = alf("A", 1, seq=0, prio="C", ident=10004, text="NOT CALIBRATED")
        ack_c = (150, "", {"time": None, "key": ("KMZ", 10004, 1), "command": "A"})
        self.assertEqual(run([HDG, c, HDG, HDG, s("HCARC,,KMZ,10004,1,A")] + [HDG] * 20, [ack_c]).violations, [])
        self.assertTrue(run([HDG, c] + [HDG] * 20, [ack_c]).violations)
        # ignored: nothing may answer
        other = (150, "", {"time": None, "key": ("FEC", 10001, 1), "command": "A"})
        self.assertEqual(run([HDG, raised] + [HDG] * 20, [other]).violations, [])
        self.assertTrue(run([HDG, raised, HDG, HDG, s("HCARC,,FEC,10001,1,A")] + [HDG] * 20, [other]).violations)


class VoyageScripts(unittest.TestCase):
    """The --rx scripts a voyage test will send (tests/data/bam): each ACN
    reads as docs/alerts.md says it must, good or bad."""
    DATA = os.path.join(HERE, "..", "data", "bam")

    def test_good_script(self):
        acns = bam.load_acns(os.path.join(self.DATA, "bam_voyage_acn.rx.csv"))
        self.assertEqual([(t, a["key"], a["command"]) for t, _, a in acns],
                         [(33000, ("KMZ", 10004, 1), "Q"), (110000, ("KMZ", 10001, 1), "A"),
                          (155000, ("KMZ", 10001, 1), "S"), (217000, ("KMZ", 10001, 1), "Q"),
                          (219000, ("KMZ", 10001, 1), "A"), (283000, (None, 0, None), "S"),
                          (285000, ("KMZ", 10001, 1), "O")])

    def test_bad_script(self):
        acns = {t: a for t, _, a in bam.load_acns(os.path.join(self.DATA, "bam_voyage_bad_acn.rx.csv"))}
        for t in (158000, 160000, 161000, 163000):  # malformed time, no flag, checksum, no such command
            self.assertIsNone(acns[t], t)
        caution = bam.Alert(("KMZ", 10004, 1), "B", "C", "NOT CALIBRATED")
        caution.state = "A"
        silenced = bam.Alert(("KMZ", 10001, 1), "B", "W", "SENSOR LOST")
        silenced.state = "S"
        expect = {30000: (caution, "refused"), 31000: (caution, "refused"), 32000: (caution, "refused"),
                  156000: (None, "refused"), 157000: (None, "refused"), 159000: (None, "ignored"),
                  162000: (silenced, "refused"), 164000: (None, "ignored")}
        for t, (alert, outcome) in expect.items():
            a = acns[t]
            self.assertEqual(bam.expected_outcome(alert, a["key"], a["command"], bam.UNIT_ALERTS), outcome, t)

if __name__ == "__main__":
    unittest.main()

#!/usr/bin/env python3
"""A voyage through compass-replay with BAM (issue 35 §3), followed by the
independent receiver (tools/bam/bam_receiver.py, written from
docs/alerts.md's layouts, not from the firmware).

The stream is tools/streams/scenarios/bam_voyage.json: a 60 s swing, then
the front end silent at 100-104 s, 150-230 s and 280-320 s (its outages,
after the swing); the unit is never calibrated, so 004 NOT CALIBRATED is
active throughout. The expected events below are written from that
scenario, the ACN scripts (tests/data/bam/*.rx.csv) and docs/alerts.md §3's
state machine: SENSOR LOST raised a second into each outage (README: the
module silent for 1 s), each ACN acting when read.

    bam_voyage_test.py COMPASS_REPLAY
"""
import os
import subprocess
import sys
import tempfile

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.normpath(os.path.join(HERE, "..", ".."))
sys.path.insert(0, os.path.join(ROOT, "tools", "bam"))
import bam_receiver as bam  # noqa: E402

DATA = os.path.join(ROOT, "tests", "data", "bam")
W, C = ("KMZ", 10001, 1), ("KMZ", 10004, 1)
TOLERANCE_S = 1.5

# (time s, alert, event): docs/alerts.md §3 applied to the scenario and the script.
EXPECTED_ACN = [
    (1, C, "raised"),                         # in force from the start: announced once BAM is
    (33, C, "repeated"),                      # Q: the caution's ALF again, unchanged
    (101, W, "raised"),
    (104, W, "rectified"),                    # the module back, not acknowledged: U
    (110, W, "cleared"),                      # A while U: normal
    (151, W, "raised"),
    (155, W, "silenced"),                     # S
    (215, W, "escalated"),                    # 60 s after its last ALF, still unacknowledged: V, escalation 1
    (217, W, "repeated"),                     # Q
    (219, W, "acknowledged"),                 # A
    (230, W, "cleared"),                      # rectified while acknowledged: normal
    (281, W, "raised"),
    (283, W, "silenced"),                     # identifier 0, S: every alert that allows it
    (285, W, "responsibility transferred"),   # O
    (320, W, "cleared"),                      # rectified while transferred: normal
]
EXPECTED_BAD = [
    (1, C, "raised"),
    (30, C, "refused A"), (31, C, "refused S"), (32, C, "refused O"),  # a caution allows none of them
    (101, W, "raised"),
    (104, W, "rectified"),
    (151, W, "active-unacknowledged"),        # active again while U
    (155, W, "silenced"),
    (156, ("KMZ", 10001, 2), "refused A"),    # an instance the unit does not have
    (157, ("KMZ", 10009, 1), "refused A"),    # an identifier of its range it does not have
    # 158-161: malformed time, another mnemonic, no status flag, a wrong checksum: ignored
    (162, W, "refused S"),                    # S while S
    # 163, 164: command X, a standardized identifier: ignored
    (215, W, "escalated"),
    (230, W, "rectified"),
    (281, W, "active-unacknowledged"),
    (320, W, "rectified"),
]

failures = []


def check(cond, what):
    if not cond:
        failures.append(what)
        print("FAIL: " + what)


def replay(replay_bin, stream, rx, out):
    with open(out, "w") as f:
        r = subprocess.run([replay_bin, "--rx", rx, stream], stdout=f, stderr=subprocess.PIPE, text=True)
    check(r.returncode == 0, f"compass-replay --rx {os.path.basename(rx)} exit {r.returncode}: {r.stderr[-300:]}")
    with open(out) as f:
        return f.read().splitlines()


def follow(lines, rx):
    return bam.follow(lines, bam.load_acns(rx) if rx else [])


def compare_events(name, rx, expected):
    got = [(t / 1000.0, key, what) for t, key, what in rx.events]
    for v in rx.violations:
        check(False, f"{name}: receiver: {v}")
    check(len(got) == len(expected), f"{name}: {len(got)} events, expected {len(expected)}: {got}")
    for (te, ke, we), (tg, kg, wg) in zip(expected, got):
        check((ke, we) == (kg, wg) and abs(te - tg) <= TOLERANCE_S,
              f"{name}: expected {we} of {ke} at {te} s, got {wg} of {kg} at {tg:.1f} s")


def write_rx(path, rows):
    def sentence(body):
        x = 0
        for ch in body:
            x ^= ord(ch)
        return f"${body}*{x:02X}"
    with open(path, "w") as f:
        f.write("t_ms,line\n")
        for t, body in rows:
            f.write(f"{t},{sentence(body)}\n")


def main(argv):
    if len(argv) != 2:
        print(__doc__, file=sys.stderr)
        return 2
    replay_bin = argv[1]
    with tempfile.TemporaryDirectory() as tmp:
        stream = os.path.join(tmp, "bam_voyage.csv")
        subprocess.run(["/usr/bin/python3", os.path.join(ROOT, "tools", "streams", "ship_motion.py"),
                        os.path.join(ROOT, "tools", "streams", "scenarios", "bam_voyage.json"), stream], check=True)

        # 1. The whole life of each alert, in order, with its counters (the
        # receiver checks each revision and escalation counter, ALC's
        # list and period, HBT's sequence, period and status).
        acn_rx = os.path.join(DATA, "bam_voyage_acn.rx.csv")
        lines = replay(replay_bin, stream, acn_rx, os.path.join(tmp, "acn.out"))
        rx = follow(lines, acn_rx)
        compare_events("voyage", rx, EXPECTED_ACN)
        escalations = [a["escalation"] for _, a in rx.alfs if a["key"] == W]
        check(max(escalations) == 1, f"voyage: escalation counters {escalations}, the repetition once")
        check(len(rx.hbt) == 5 and sum(1 for h in rx.hbt if h[2] == "V") >= 2,
              f"voyage: HBT {rx.hbt}: every 60 s, V while the heading is null")
        check(not any(line.startswith("$HCALR") for line in lines[40:]), "voyage: ALR sent with BAM in force")
        alc = [line for line in lines if line.startswith("$HCALC")]
        check(len(alc) == 11, f"voyage: {len(alc)} ALC in 360 s, not one every 30 s from 30 s")

        # 2. Bad ACNs: refused with ARC or ignored, and nothing changes: the
        # alerts' sentences are those of the same voyage with only the
        # script's one valid command (S at 155 s).
        bad_rx = os.path.join(DATA, "bam_voyage_bad_acn.rx.csv")
        bad = replay(replay_bin, stream, bad_rx, os.path.join(tmp, "bad.out"))
        compare_events("bad ACNs", follow(bad, bad_rx), EXPECTED_BAD)
        good_rx = os.path.join(tmp, "good.rx.csv")
        write_rx(good_rx, [(0, "PKMZC,UNLOCK"), (0, "PKMZC,SET,ALERTS,BAM"), (155000, "IIACN,,KMZ,10001,1,S,C")])
        good = replay(replay_bin, stream, good_rx, os.path.join(tmp, "good.out"))
        alerts = ("$HCALF", "$HCALC", "$HCHBT")
        check([x for x in bad if x.startswith(alerts)] == [x for x in good if x.startswith(alerts)],
              "bad ACNs changed the alerts' sentences")
        check(sum(x.startswith("$HCARC") for x in bad) == 6, "bad ACNs: six ARC")

        # 3. The settings: ALERTS and HBT, their errors; HBT at its interval;
        # ALR's ACK ignored with BAM, BAM's ACN ignored with ALR.
        set_rx = os.path.join(tmp, "set.rx.csv")
        write_rx(set_rx, [(0, "PKMZC,UNLOCK"), (0, "PKMZC,GET,ALERTS"), (0, "PKMZC,GET,HBT"),
                          (500, "PKMZC,SET,ALERTS,NMEA"), (500, "PKMZC,SET,HBT,0"), (500, "PKMZC,SET,HBT,256"),
                          (1000, "IIACN,,KMZ,10004,1,Q,C"), (2000, "PKMZC,SET,HBT,20"),
                          (2000, "PKMZC,SET,ALERTS,BAM"), (2000, "PKMZC,SET,HBT,2"), (2000, "PKMZC,GET,ALERTS"),
                          (2000, "PKMZC,GET,HBT"), (102000, "IIACK,001")])
        out = replay(replay_bin, stream, set_rx, os.path.join(tmp, "set.out"))
        replies = [x.split("*")[0] for x in out if x.startswith("$PKMZR")]
        check(replies[:11] == ["$PKMZR,OK,UNLOCK", "$PKMZR,ALERTS,ALR", "$PKMZR,HBT,60", "$PKMZR,ERR,ALERTS,RANGE",
                               "$PKMZR,ERR,HBT,RANGE", "$PKMZR,ERR,HBT,RANGE", "$PKMZR,OK,HBT",
                               "$PKMZR,OK,ALERTS", "$PKMZR,ERR,SENT,BANDWIDTH", "$PKMZR,ALERTS,BAM",
                               "$PKMZR,HBT,20"],
              f"settings: replies {replies[:11]}")
        before_bam = out[:out.index(next(x for x in out if x.startswith("$PKMZR,OK,ALERTS")))]
        check(not any(x.startswith(("$HCALF", "$HCARC", "$HCALC", "$HCHBT")) for x in before_bam),
              "ALR in force: a BAM sentence (the ACN must be ignored)")
        srx = follow(out, None)
        check(not srx.violations, f"settings: receiver: {srx.violations}")
        check(len(srx.hbt) == 17 and all(h[1] == 20.0 for h in srx.hbt), f"HBT every 20 s: {srx.hbt}")
        check([w for t, k, w in srx.events if k == W][:2] == ["raised", "rectified"],
              f"ACK with BAM in force acknowledged 001: {srx.events}")
    print(f"bam_voyage_test: {len(failures)} failures")
    return 1 if failures else 0


if __name__ == "__main__":
    sys.exit(main(sys.argv))

#!/usr/bin/env python3
"""compass-live as a technician uses it (issue: what an integrator expects).

    compass_live_test.py COMPASS_LIVE STREAM.csv

Starts compass-live on its own pseudo-terminal with an EEPROM file, and
through that terminal: six GETs written at once are all answered, in order;
UNLOCK, SET,ALIGN, SAVE and REBOOT restart the firmware as a software reset
(GET,RESET answers SWR) with the alignment kept; a second run on the same
EEPROM file (a power cycle) still has it, and reads POR; --mode bogus is an
error; --help prints the usage and exits 0. Stdlib only.
"""
import os
import select
import subprocess
import sys
import tempfile
import time
import tty


def checksum(body):
    x = 0
    for c in body:
        x ^= ord(c)
    return x


def line(body):
    return f"${body}*{checksum(body):02X}\r\n".encode()


class Live:
    def __init__(self, binary, stream, eeprom, seconds=60, extra=()):
        self.p = subprocess.Popen([binary, "--pty", "--seconds", str(seconds), "--eeprom", eeprom, *extra, stream],
                                  stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
        first = self.p.stdout.readline()
        if not first.startswith("compass-live: pty "):
            raise SystemExit(f"FAIL: no pty announced: {first!r} {self.p.stderr.read()}")
        self.fd = os.open(first.split()[-1], os.O_RDWR | os.O_NOCTTY)
        tty.setraw(self.fd)
        self.buf = b""

    def answers(self, count, timeout=10.0):
        """The next `count` $PKMZR answers (bodies without the checksum)."""
        out, deadline = [], time.time() + timeout
        while len(out) < count and time.time() < deadline:
            r, _, _ = select.select([self.fd], [], [], max(deadline - time.time(), 0.0))
            if r:
                self.buf += os.read(self.fd, 4096)
            while b"\r\n" in self.buf:
                raw, self.buf = self.buf.split(b"\r\n", 1)
                text = raw.decode(errors="replace")
                if text.startswith("$PKMZR,") and not text.startswith("$PKMZR,CAL,PROGRESS"):
                    body, cs = text[1:].split("*")
                    if int(cs, 16) != checksum(body):
                        raise SystemExit(f"FAIL: bad checksum on {text}")
                    out.append(body[len("PKMZR,"):])
        return out

    def ask(self, *bodies, timeout=10.0):
        os.write(self.fd, b"".join(line(b) for b in bodies))  # all at once
        return self.answers(len(bodies), timeout)

    def drain(self, seconds):
        """Everything the unit sends for `seconds`, as text; answers in it are dropped."""
        got, deadline = b"", time.time() + max(seconds, 0.0)
        while time.time() < deadline:
            r, _, _ = select.select([self.fd], [], [], max(deadline - time.time(), 0.0))
            if r:
                got += os.read(self.fd, 4096)
        got, self.buf = self.buf + got, b""
        return got.decode(errors="replace")

    def close(self):
        os.close(self.fd)
        self.p.terminate()
        self.p.wait(timeout=10)


def expect(got, want, what):
    if got != want:
        raise SystemExit(f"FAIL: {what}: got {got}, want {want}")
    print(f"ok: {what}: {' | '.join(got)}")


def main():
    binary, stream = sys.argv[1], sys.argv[2]
    bogus = subprocess.run([binary, "--pty", "--mode", "bogus", stream], capture_output=True, text=True)
    if bogus.returncode != 2 or "bogus" not in bogus.stderr:
        raise SystemExit(f"FAIL: --mode bogus exited {bogus.returncode}: {bogus.stderr}")
    print("ok: --mode bogus is an error: " + bogus.stderr.strip())
    helped = subprocess.run([binary, "--help"], capture_output=True, text=True)
    if helped.returncode != 0 or not helped.stdout.startswith("usage: compass-live") or "--rx FILE" not in helped.stdout:
        raise SystemExit(f"FAIL: --help exited {helped.returncode}: {helped.stdout}{helped.stderr}")
    print("ok: --help answers with the usage and the options")
    with tempfile.TemporaryDirectory() as d:
        eeprom = os.path.join(d, "eeprom.bin")
        live = Live(binary, stream, eeprom)
        try:
            gets = ["PKMZC,GET,DIP", "PKMZC,GET,ALIGN", "PKMZC,GET,MODE", "PKMZC,GET,RESET", "PKMZC,GET,BAUD",
                    "PKMZC,GET,ROTDAMP"]
            expect(live.ask(*gets), ["DIP,53.00", "ALIGN,0.0", "MODE,VECTOR", "RESET,POR", "BAUD,4800",
                                     "ROTDAMP,1.0"], "six GETs at once")
            expect(live.ask("PKMZC,UNLOCK", "PKMZC,SET,ALIGN,3.0", "PKMZC,SAVE"),
                   ["OK,UNLOCK", "OK,ALIGN", "OK,SAVE"], "UNLOCK, SET, SAVE")
            time.sleep(1.0)  # the save's words, 2 ms each
            expect(live.ask("PKMZC,REBOOT"), ["OK,REBOOT"], "REBOOT")
            time.sleep(0.5)
            expect(live.ask("PKMZC,GET,RESET", "PKMZC,GET,ALIGN"), ["RESET,SWR", "ALIGN,3.0"],
                   "after the software reset")
        finally:
            live.close()
        live = Live(binary, stream, eeprom)  # a power cycle: the EEPROM file kept
        try:
            expect(live.ask("PKMZC,GET,RESET", "PKMZC,GET,ALIGN"), ["RESET,POR", "ALIGN,3.0"],
                   "after a power cycle")
        finally:
            live.close()
    return 0


if __name__ == "__main__":
    sys.exit(main())

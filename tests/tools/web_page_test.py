#!/usr/bin/env python3
"""The commissioning page in a real browser (ctest Tool.CommissioningPage,
issue 36 section 2): headless Chromium driven by Selenium against
tools/compass-tool web, bridged to compass-live's pty, the unit's real
serial path. The tool's end of the line is a pty of the test's own,
relayed to compass-live's, so that compass-live can be powered off and on
while the page's server keeps its port.

    web_page_test.py COMPASS_LIVE DATA_DIR OUT_DIR

- a whole commissioning through the page alone on the simulator kit's
  swing: Unlock, Start, the sectors plot reaching the unit's 18/18,
  Finish (the verdict OK explained, DEV,OK, ALIGN and the card from the
  unit's DEV points), Save, Lock; a power cycle, and the page reads back
  ALIGN as DEV's A, the calibration and CALIBRATED;
- a refused setting shown at its field in the unit's words, with what it
  means (a decimal comma; a value out of range);
- a backup downloaded, the unit changed and saved, the backup restored
  through the page (the progress bar to its end, the question answered
  yes) and the settings back as the file's;
- the lock's countdown: Unlock shows the window's seconds going down, Lock
  shows it locked.
Screenshots of each go to OUT_DIR (swing.png is taken during the swing).
"""
import json
import os
import pty
import re
import select
import shutil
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
LIVE, DATA, OUT = sys.argv[1:4] if len(sys.argv) >= 4 else (
    os.path.join(ROOT, "build/host/bin/compass-live"), os.path.join(ROOT, "tests/data"),
    os.path.join(ROOT, "build/host/web_page"))
del sys.argv[1:4]
KIT = os.path.join(DATA, "commissioning_kit.csv")
KIT_RX = os.path.join(DATA, "commissioning_kit.rx.csv")


class Line:
    """compass-live behind a relay: the tool's pty stays while the unit is
    powered off and on."""

    def __init__(self, eeprom):
        self.eeprom = eeprom
        self.master, slave = pty.openpty()
        tty.setraw(self.master)
        tty.setraw(slave)
        self.tool_port = os.ttyname(slave)
        self.tool_slave = slave  # kept open: the port stays while the unit restarts
        self.unit_fd = None
        self.live = None
        self.lock = threading.Lock()
        self.stopped = False
        threading.Thread(target=self.relay, daemon=True).start()

    def power_on(self):
        self.live = subprocess.Popen([LIVE, "--pty", "--seconds", "0", "--eeprom", self.eeprom, "--rx", KIT_RX, KIT],
                                     stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
        first = self.live.stdout.readline()
        assert first.startswith("compass-live: pty "), first
        fd = os.open(first.split()[-1], os.O_RDWR | os.O_NOCTTY)
        tty.setraw(fd)
        with self.lock:
            self.unit_fd = fd
        self.started = time.monotonic()

    def power_off(self):
        if self.live is None:
            return
        with self.lock:
            fd, self.unit_fd = self.unit_fd, None
        self.live.terminate()
        self.live.communicate(timeout=10)
        self.live = None
        os.close(fd)

    def relay(self):
        while not self.stopped:
            with self.lock:
                fds = [self.master] + ([self.unit_fd] if self.unit_fd is not None else [])
            try:
                r, _, _ = select.select(fds, [], [], 0.05)
            except (OSError, ValueError):
                continue
            with self.lock:
                for fd in r:
                    try:
                        data = os.read(fd, 4096)
                    except OSError:
                        continue
                    other = self.unit_fd if fd == self.master else self.master
                    if other is not None and data:
                        os.write(other, data)

    def close(self):
        if self.live is not None:
            self.power_off()
        self.stopped = True


def chromium(downloads):
    from selenium import webdriver
    from selenium.webdriver.chrome.service import Service
    opts = webdriver.ChromeOptions()
    for a in ("--headless", "--no-sandbox", "--disable-gpu", "--disable-quic", "--no-first-run",
              "--disable-background-networking", "--disable-component-update", "--disable-sync",
              f"--user-data-dir={tempfile.mkdtemp(prefix='chromium-')}", "--window-size=1400,1500"):
        opts.add_argument(a)
    opts.binary_location = shutil.which("chromium") or "/usr/bin/chromium"
    opts.add_experimental_option("prefs", {"download.default_directory": downloads,
                                           "download.prompt_for_download": False})
    d = webdriver.Chrome(service=Service(shutil.which("chromedriver") or "/usr/bin/chromedriver"), options=opts)
    d.execute_cdp_cmd("Page.setDownloadBehavior", {"behavior": "allow", "downloadPath": downloads})
    return d


class CommissioningPage(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        os.makedirs(OUT, exist_ok=True)
        cls.dir = tempfile.TemporaryDirectory()
        cls.downloads = os.path.join(cls.dir.name, "downloads")
        os.mkdir(cls.downloads)
        cls.line = Line(os.path.join(cls.dir.name, "unit.eeprom"))
        cls.web = subprocess.Popen([TOOL, "--port", cls.line.tool_port, "web", "--no-browser", "--http-port", "0"],
                                   cwd=cls.dir.name, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True)
        first = cls.web.stdout.readline()
        m = re.search(r"(http://127\.0\.0\.1:\d+/)", first)
        assert m, first + cls.web.stderr.read()
        cls.url = m.group(1)
        cls.d = chromium(cls.downloads)
        cls.d.get(cls.url)

    @classmethod
    def tearDownClass(cls):
        cls.d.quit()
        cls.web.terminate()
        cls.web.communicate(timeout=20)
        cls.line.close()
        cls.dir.cleanup()

    def shot(self, name):
        self.d.save_screenshot(os.path.join(OUT, name))

    def text(self, id_):
        return self.d.find_element("id", id_).text

    def wait(self, what, test, timeout=30.0):
        deadline = time.monotonic() + timeout
        from selenium.common.exceptions import NoSuchElementException, StaleElementReferenceException
        while time.monotonic() < deadline:
            try:
                got = test()
            except (NoSuchElementException, StaleElementReferenceException):
                got = None  # the page is redrawing what is looked at
            if got:
                return got
            time.sleep(0.25)
        self.shot(f"failed-{what.replace(' ', '_')[:40]}.png")
        self.fail(f"{what} not within {timeout:.0f} s; the page's last reply: {self.text('last')!r}")

    def replied(self, words):
        """Whether the page's log of replies has one with `words` (since the last mark)."""
        lines = self.d.execute_script("return Array.from(document.querySelectorAll('#replies li'))"
                                      ".map(li => li.textContent)")
        return any(words in l for l in lines[self.mark:])

    def mark_replies(self):
        self.mark = self.d.execute_script("return document.querySelectorAll('#replies li').length")

    mark = 0

    def click(self, id_):
        self.d.find_element("id", id_).click()

    def settings_loaded(self):
        return self.wait("the settings read", lambda: self.d.find_elements("css selector", "#settings input"), 40)

    def field(self, key):
        return self.d.find_element("css selector", f'input[data-key="{key}"]')

    def set_field(self, key, value):
        f = self.field(key)
        f.clear()
        f.send_keys(value)
        self.d.find_element("css selector", f'div.setting[data-key="{key}"] button.set').click()

    def unlock(self):
        self.click("unlock")
        self.wait("unlocked", lambda: self.text("lock") == "unlocked")

    def setUp(self):
        if self.line.live is None:  # the unit is powered when a test needs it
            self.line.power_on()
            self.click("reload")
        elif self.text("cal") == "RUNNING":  # a swing an earlier test left
            self.click("cal-abort")
            self.wait("the swing aborted", lambda: self.text("cal") != "RUNNING")

    def test_1_a_whole_commissioning_through_the_page(self):
        # The kit's swing starts at power-up: Start at once, the rest after.
        self.wait("the unit heard", lambda: self.text("conn") == "connected")
        self.click("cal-start")
        self.wait("the swing running", lambda: self.text("cal") == "RUNNING")
        self.assertLess(time.monotonic() - self.line.started, 15, "too late for the kit's swing")
        self.settings_loaded()
        self.assertRegex(self.text("version"), r"^\d+\.\d+\.\d+ \(layout \d+\)$")
        swing_shot = False
        t0 = time.monotonic()
        while self.text("sector-count") != "18/18":
            self.assertLess(time.monotonic() - t0, 150, f"sectors {self.text('sector-count')}")
            n = int(self.text("sector-count").split("/")[0])
            if not swing_shot and n >= 10:
                self.shot("swing.png")  # README's picture: the sectors filling in
                swing_shot = True
            time.sleep(0.5)
        filled = len(self.d.find_elements("css selector", "#sectors path.sector.filled"))
        print(f"the unit's count 18/18 after {time.monotonic() - t0:.0f} s; the page filled {filled} of 18 "
              f"sectors from the heading")
        self.assertGreaterEqual(filled, 17)
        self.assertIn(self.text("hint"), ("OK", "TOOFAST", "TOOSLOW", "TILTED"))
        self.click("cal-finish")
        self.wait("the verdict", lambda: "CAL,OK,18" in self.text("verdict"))
        self.assertIn("the swing is good", self.text("verdict-meaning"))
        dev = self.wait("the deviation fit", lambda: re.search(r"DEV,OK,(-?[\d.]+),", self.text("dev-result")))
        points = self.wait("the card's 36 points",
                           lambda: len(self.d.find_elements("css selector", "#card circle.card-point")) == 36
                           and self.d.find_elements("css selector", "#card circle.card-point"), 60)
        self.assertTrue(self.d.find_element("id", "align-bar"))
        # The unit's card is B..E's curve at every 10 deg (the kit's: none, all 0.0).
        values = [float(p.get_attribute("data-value")) for p in points]
        self.assertEqual(len(values), 36)
        self.shot("finished.png")
        align = f"{float(dev.group(1)):.1f}"
        self.mark_replies()
        self.click("save")
        self.wait("OK,SAVE", lambda: self.replied("$PKMZR,OK,SAVE"))
        self.click("lock-btn")
        self.wait("locked", lambda: self.text("lock") == "locked")
        # A power cycle: the EEPROM file kept, the page read again.
        time.sleep(1.0)  # the save's words
        self.line.power_off()
        self.line.power_on()
        self.d.refresh()
        self.settings_loaded()
        self.wait("CALIBRATED after the power cycle", lambda: self.text("cal") == "CALIBRATED")
        self.assertEqual(self.field("ALIGN").get_attribute("value"), align)
        self.assertNotEqual(self.field("CALDATA").get_attribute("value"), "NONE")
        self.shot("after_power_cycle.png")

    def test_2_a_refused_setting_is_shown_at_its_field(self):
        self.settings_loaded()
        self.unlock()
        self.set_field("ALIGN", "3,0")
        err = self.wait("ALIGN's refusal", lambda: self.d.find_element("css selector", '[data-err="ALIGN"]').text)
        self.assertIn("$PKMZR,ERR,FIELDS,TOOMANY", err)
        self.assertIn("a decimal comma? A comma separates fields: write 3.0", err)
        self.set_field("DIP", "95")
        err = self.wait("DIP's refusal", lambda: self.d.find_element("css selector", '[data-err="DIP"]').text)
        self.assertIn("$PKMZR,ERR,DIP,RANGE", err)
        self.assertIn("out of DIP's range (-80.00..80.00)", err)
        self.shot("refused.png")
        self.click("lock-btn")
        self.wait("locked", lambda: self.text("lock") == "locked")

    def test_3_a_backup_downloaded_and_restored(self):
        self.settings_loaded()
        self.click("backup")
        path = self.wait("the download", lambda: [os.path.join(self.downloads, f) for f in os.listdir(self.downloads)
                                                  if f.endswith(".json")], 30)[0]
        time.sleep(0.5)
        with open(path) as f:
            record = json.load(f)
        self.assertEqual(len(record["answers"]), 67)
        arm_z = next(a for a in record["answers"] if a.startswith("ARM,Z,"))
        # The unit changed and saved; then the backup back through the page.
        self.unlock()
        self.mark_replies()
        self.set_field("ARM,Z", "4.5")
        self.wait("ARM,Z set", lambda: self.replied("$PKMZR,ARM,Z,4.5"))
        self.click("save")
        self.wait("OK,SAVE", lambda: self.replied("$PKMZR,OK,SAVE"))
        self.d.find_element("id", "restore-file").send_keys(path)
        self.click("restore-go")
        self.wait("the question", lambda: self.d.find_element("id", "confirm").get_attribute("open") is not None, 90)
        bar = self.d.find_element("id", "restore-bar")
        self.assertEqual(bar.get_attribute("value"), bar.get_attribute("max"))
        self.assertIn("save them", self.text("confirm-text"))
        self.shot("restore.png")
        self.click("confirm-yes")
        self.wait("restored and saved", lambda: "restored and saved" in self.text("restore-log"), 60)
        self.assertIn("the unit's own settings first", self.text("restore-log"))
        self.assertTrue([f for f in os.listdir(self.dir.name) if f.startswith("unit-before-restore-")])
        self.settings_loaded()
        self.wait("ARM,Z as the file's", lambda: self.field("ARM,Z").get_attribute("value") == arm_z.split(",")[2])

    def test_4_the_locks_countdown(self):
        self.settings_loaded()
        self.click("lock-btn")
        self.wait("locked", lambda: self.text("lock") == "locked")
        self.unlock()
        first = int(self.wait("the countdown", lambda: re.match(r"(\d+) s left", self.text("lock-left"))).group(1))
        self.assertGreaterEqual(first, 115)
        self.assertLessEqual(first, 120)
        time.sleep(3.0)
        later = int(re.match(r"(\d+) s left", self.text("lock-left")).group(1))
        self.assertLess(later, first - 1)
        self.shot("countdown.png")
        self.click("lock-btn")
        self.wait("locked", lambda: self.text("lock") == "locked" and self.text("lock-left") == "")


if __name__ == "__main__":
    unittest.main(verbosity=2)

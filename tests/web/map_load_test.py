#!/usr/bin/python3
"""The live map with 50 robots, in headless Chromium: cobot-server naming 50 robots, a publisher
of their statuses at 10 Hz (web-status-flood, instead of 50 robot processes) and cobot-web, all
on the test's DDS domain (loopback). Every robot is drawn, and the drawn poses change at least 5
times a second (counted in the page by watching one robot's drawn position). Also measures the
first page's load. Results in $COBOT_WEB_SCREENSHOTS/map50.json and map50-desktop.png."""

import json
import os
import re
import shutil
import signal
import subprocess
import sys
import tempfile
import time
import unittest

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from browser_test import BIN, DOMAIN, SHOTS, USERS, browser  # noqa: E402
from selenium.webdriver.common.by import By  # noqa: E402
from selenium.webdriver.support import expected_conditions as EC  # noqa: E402
from selenium.webdriver.support.ui import WebDriverWait  # noqa: E402

ROBOTS = 50


class MapWithFiftyRobots(unittest.TestCase):
    def setUp(self):
        os.makedirs(SHOTS, exist_ok=True)
        self.dir = tempfile.mkdtemp(prefix="cobot-web-map50-")
        with open(os.path.join(self.dir, "users.yaml"), "w") as f:
            email, _, password = USERS["Test Admin"]
            with open(os.path.join(self.dir, "admin.password"), "w") as p:
                p.write(password + "\n")
            f.write(f'users:\n  - name: "Test Admin"\n    email: {email}\n    role: administrator\n'
                    "    password_file: admin.password\n")
        common = ["--domain", DOMAIN, "--profile", "loopback"]
        robots = [a for i in range(1, ROBOTS + 1) for a in ("--robot", f"r{i:02d}@lobby")]
        self.procs = []
        self.start("server", [f"{BIN}/cobot-server", "--data-dir", os.path.join(self.dir, "data"),
                              "--users", os.path.join(self.dir, "users.yaml")] + common + robots)
        self.start("flood", [f"{BIN}/web-status-flood", "--robots", str(ROBOTS), "--hz", "10"] + common)
        self.start("web", [f"{BIN}/cobot-web", "--port", "0"] + common)
        give_up = time.monotonic() + 20
        while not re.search(r"serving http://127\.0\.0\.1:\d+/", self.log("web")) and time.monotonic() < give_up:
            time.sleep(0.1)
        self.url = re.search(r"serving (http://127\.0\.0\.1:\d+/)", self.log("web")).group(1)
        self.driver = browser(1280, 900)

    def tearDown(self):
        self.driver.quit()
        for p in self.procs:
            os.killpg(p.pid, signal.SIGTERM)
        for p in self.procs:
            p.wait(20)
        for name in ("server", "flood", "web"):
            shutil.copy(os.path.join(self.dir, name + ".log"), os.path.join(SHOTS, "map50-" + name + ".log"))
        shutil.rmtree(self.dir, ignore_errors=True)

    def start(self, name, argv):
        log = open(os.path.join(self.dir, name + ".log"), "w")
        self.procs.append(subprocess.Popen(argv, stdout=log, stderr=subprocess.STDOUT, start_new_session=True))

    def log(self, name):
        with open(os.path.join(self.dir, name + ".log")) as f:
            return f.read()

    def test_fifty_robots_move_at_least_five_times_a_second(self):
        d = self.driver
        wait = WebDriverWait(d, 60, poll_frequency=0.1)
        d.get(self.url)
        wait.until(EC.element_to_be_clickable((By.ID, "signin-button")))
        first_page = d.execute_script("const n = performance.getEntriesByType('navigation')[0];"
                                      "return {interactive: n.domInteractive, loaded: n.loadEventEnd};")
        d.find_element(By.ID, "user").send_keys("Test Admin")
        d.find_element(By.ID, "password").send_keys(USERS["Test Admin"][2])
        d.find_element(By.ID, "signin-button").click()
        wait.until(lambda d: len(d.find_elements(By.CSS_SELECTOR, "g.robot[data-x]")) >= ROBOTS)
        map_page = d.execute_script("const n = performance.getEntriesByType('navigation')[0];"
                                    "return {interactive: n.domInteractive, loaded: n.loadEventEnd, "
                                    "first_robot_drawn: window.__firstDraw};")
        # Count, in the page, how often robot r25's drawn position changes over 5 s.
        changes = d.execute_async_script("""
            const done = arguments[0];
            const g = document.querySelector("g.robot[data-robot='r25']");
            let n = 0;
            new MutationObserver(() => n++).observe(g, {attributes: true, attributeFilter: ['transform']});
            setTimeout(() => done(n), 5000);""")
        rate = changes / 5.0
        d.save_screenshot(os.path.join(SHOTS, "map50-desktop.png"))
        result = {"robots": ROBOTS, "drawn_pose_updates_per_s": rate, "page_rate_text": d.find_element(By.ID, "rate").text,
                  "signin_page_ms": first_page, "map_page_ms": map_page}
        with open(os.path.join(SHOTS, "map50.json"), "w") as f:
            json.dump(result, f, indent=2)
        print(json.dumps(result))
        self.assertGreaterEqual(rate, 5.0, result)


if __name__ == "__main__":
    unittest.main(verbosity=2)

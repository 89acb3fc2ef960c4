#!/usr/bin/python3
"""The website in a real browser: headless Chromium driven by Selenium against real processes
on the test's own DDS domain (loopback): cobot-server, cobot-sim with two robots (each a
cobot-robot process it starts) and cobot-web. Signs in, books a delivery, sees it on the Gantt
chart and its robot move on the map, cancels it as its owner, sees another user refused and an
administrator cancel anyone's, and a hostile message shown as text. Screenshots of every page,
desktop and 390 px wide, go to $COBOT_WEB_SCREENSHOTS; measurements to measurements.json there.

Run by ctest (LABELS web) with COBOT_DOMAIN and COBOT_BIN_DIR set."""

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

from selenium import webdriver
from selenium.common.exceptions import NoSuchElementException, StaleElementReferenceException, WebDriverException
from selenium.webdriver.chrome.service import Service
from selenium.webdriver.common.by import By
from selenium.webdriver.support import expected_conditions as EC
from selenium.webdriver.support.ui import Select, WebDriverWait

BIN = os.environ.get("COBOT_BIN_DIR", "build/bin")
DOMAIN = os.environ.get("COBOT_DOMAIN", "0")
SHOTS = os.environ.get("COBOT_WEB_SCREENSHOTS", os.path.join(tempfile.gettempdir(), "cobot-web-shots"))
USERS = {
    "Test Admin": ("admin@example.org", True, "test-admin-password"),
    "Alice Example": ("alice@example.org", False, "alice-password-1"),
    "Bob Example": ("bob@example.org", False, "bob-password-12"),
}
HOSTILE = '<img src=x onerror="window.__pwned=1"><script>window.__pwned=1</script>&amp; "quoted"'


class Fleet:
    """server + sim (+ robots) + web, killed at the end whatever happened."""

    def __init__(self):
        self.dir = tempfile.mkdtemp(prefix="cobot-web-browser-")
        with open(os.path.join(self.dir, "users.yaml"), "w") as f:
            f.write("users:\n")
            for i, (name, (email, admin, password)) in enumerate(USERS.items()):
                with open(os.path.join(self.dir, f"{i}.password"), "w") as p:
                    p.write(password + "\n")
                f.write(f'  - name: "{name}"\n    email: {email}\n    role: {"administrator" if admin else "user"}\n'
                        f"    password_file: {i}.password\n")
        self.procs = {}
        self.argv = {}
        common = ["--domain", DOMAIN, "--profile", "loopback"]
        robots = ["--robot", "cobot1@lobby", "--robot", "cobot2@elevator"]
        self.start("server", [f"{BIN}/cobot-server", "--data-dir", os.path.join(self.dir, "data"), "--sim-clock",
                              "--users", os.path.join(self.dir, "users.yaml")] + common + robots)
        self.start("sim", [f"{BIN}/cobot-sim", "--rate", "3", "--start-time", "2026-01-05T09:00:00Z", "--spawn-robots",
                           f"{BIN}/cobot-robot", "--wait", "60", "--user", "Test Admin", "--password-file",
                           os.path.join(self.dir, "0.password")] + common + robots)
        self.start("web", [f"{BIN}/cobot-web", "--port", "0", "--timeout", "5"] + common)
        self.url = self.wait_for(lambda: re.search(r"serving (http://127\.0\.0\.1:\d+/)", self.log("web")), 20).group(1)

    def start(self, name, argv=None):
        self.argv[name] = argv = argv or self.argv[name]
        log = open(os.path.join(self.dir, name + ".log"), "a")
        self.procs[name] = subprocess.Popen(argv, stdout=log, stderr=subprocess.STDOUT, start_new_session=True)

    def kill(self, name):
        p = self.procs.pop(name)
        os.killpg(p.pid, signal.SIGTERM)
        p.wait(20)

    def log(self, name):
        with open(os.path.join(self.dir, name + ".log")) as f:
            return f.read()

    @staticmethod
    def wait_for(check, seconds):
        give_up = time.monotonic() + seconds
        while time.monotonic() < give_up:
            value = check()
            if value:
                return value
            time.sleep(0.1)
        raise TimeoutError(f"not within {seconds} s")

    def stop(self):
        for p in reversed(list(self.procs.values())):
            try:
                os.killpg(p.pid, signal.SIGTERM)
            except ProcessLookupError:
                pass
        for p in self.procs.values():
            try:
                p.wait(10)
            except subprocess.TimeoutExpired:
                os.killpg(p.pid, signal.SIGKILL)
                p.wait()


def browser(width, height):
    options = webdriver.ChromeOptions()
    options.binary_location = "/usr/bin/chromium"
    for arg in ("--headless=new", "--no-sandbox", "--disable-dev-shm-usage", "--disable-gpu",
                f"--window-size={width},{height}", "--no-first-run", "--disable-extensions"):
        options.add_argument(arg)
    options.set_capability("goog:loggingPrefs", {"browser": "ALL"})
    d = webdriver.Chrome(service=Service("/usr/bin/chromedriver"), options=options)
    if width < 500:  # a window is never that narrow: a phone's screen, emulated
        d.execute_cdp_cmd("Emulation.setDeviceMetricsOverride",
                          {"width": width, "height": height, "deviceScaleFactor": 1, "mobile": True})
    return d


class WebsiteInABrowser(unittest.TestCase):
    @classmethod
    def setUpClass(cls):
        os.makedirs(SHOTS, exist_ok=True)
        cls.fleet = Fleet()
        cls.measured = {}
        cls.drivers = []

    @classmethod
    def tearDownClass(cls):
        for d in cls.drivers:
            d.quit()
        cls.fleet.stop()
        with open(os.path.join(SHOTS, "measurements.json"), "w") as f:
            json.dump(cls.measured, f, indent=2)
        for name in ("server", "sim", "web"):
            shutil.copy(os.path.join(cls.fleet.dir, name + ".log"), os.path.join(SHOTS, name + ".log"))
        shutil.rmtree(cls.fleet.dir, ignore_errors=True)

    def new_browser(self, width=1280, height=900):
        d = browser(width, height)
        self.drivers.append(d)
        return d

    def wait(self, d, condition, seconds=30):
        # A poll that lands while the page navigates away (after a sign-in, say) is polled again.
        return WebDriverWait(d, seconds, poll_frequency=0.1,
                             ignored_exceptions=(NoSuchElementException, StaleElementReferenceException,
                                                 WebDriverException)).until(condition)

    def sign_in(self, d, name, next_page=None):
        d.get(self.fleet.url + ("index.html" + (f"?next=/{next_page}" if next_page else "")))
        self.wait(d, EC.element_to_be_clickable((By.ID, "signin-button")))
        d.find_element(By.ID, "user").send_keys(name)
        d.find_element(By.ID, "password").send_keys(USERS[name][2])
        d.find_element(By.ID, "signin-button").click()
        self.wait(d, EC.presence_of_element_located((By.ID, "who")), 40)
        self.assertIn(name, d.find_element(By.ID, "who").text)

    def shot(self, d, name):
        d.save_screenshot(os.path.join(SHOTS, name + ".png"))

    def api(self, d, method, path, body=None):
        """A request from the page's own session (cookie and CSRF token), as its scripts make them."""
        return d.execute_async_script("""
            const [method, path, body, done] = arguments;
            fetch('/api/v1/me').then(r => r.json()).then(me => fetch('/api/v1/' + path, {method,
                headers: {'X-CSRF-Token': me.csrf, 'Content-Type': 'application/json'},
                body: body === null ? undefined : JSON.stringify(body)}))
              .then(async r => done({status: r.status, body: await r.json()}))
              .catch(e => done({status: 0, body: String(e)}));""", method, path, body)

    def book(self, d, type_, to, **fields):
        d.get(self.fleet.url + "book.html")
        self.wait(d, EC.element_to_be_clickable((By.ID, "book-button")))
        Select(d.find_element(By.ID, "type")).select_by_value(type_)
        for name, value in fields.items():
            d.find_element(By.ID, name).send_keys(value)
        if to:
            d.find_element(By.ID, "to").send_keys(to)
        d.find_element(By.ID, "book-button").click()
        booked = self.wait(d, EC.presence_of_element_located((By.CSS_SELECTOR, "#booked, #book-error")), 30)
        self.assertEqual(booked.get_attribute("id"), "booked", booked.text)
        task = int(d.find_element(By.ID, "book-result").get_attribute("data-task-id"))
        robot = re.search(r"on (\S+),", booked.text).group(1)
        return task, robot

    def book_later(self, d, type_, to, **fields):
        """A booking with a window two hours ahead (the custom window of the form)."""
        d.get(self.fleet.url + "book.html")
        self.wait(d, EC.element_to_be_clickable((By.ID, "book-button")))
        now = self.api(d, "GET", "fleet")["body"]["now"]
        Select(d.find_element(By.ID, "type")).select_by_value(type_)
        d.find_element(By.ID, "to").send_keys(to)
        for name, value in fields.items():
            d.find_element(By.ID, name).send_keys(value)
        d.find_element(By.CSS_SELECTOR, "input[name='when'][value='window']").click()
        fmt = lambda ms: time.strftime("%Y-%m-%dT%H:%M", time.gmtime(ms / 1000))
        d.execute_script("document.getElementById('start').value = arguments[0];"
                         "document.getElementById('end').value = arguments[1];", fmt(now + 2 * 3600e3), fmt(now + 3 * 3600e3))
        d.find_element(By.ID, "book-button").click()
        booked = self.wait(d, EC.presence_of_element_located((By.CSS_SELECTOR, "#booked, #book-error")), 30)
        self.assertEqual(booked.get_attribute("id"), "booked", booked.text)
        return int(d.find_element(By.ID, "book-result").get_attribute("data-task-id")), None

    def test_the_whole_journey(self):
        d = self.new_browser()
        # The sign-in page, its load measured in the browser.
        d.get(self.fleet.url)
        self.wait(d, EC.element_to_be_clickable((By.ID, "signin-button")))
        nav = d.execute_script("const n = performance.getEntriesByType('navigation')[0]; "
                               "return {interactive: n.domInteractive, loaded: n.loadEventEnd};")
        self.measured["signin_page_ms"] = nav
        self.shot(d, "signin-desktop")
        # A wrong password is refused on the page.
        d.find_element(By.ID, "user").send_keys("Alice Example")
        d.find_element(By.ID, "password").send_keys("wrong-password")
        d.find_element(By.ID, "signin-button").click()
        self.wait(d, lambda d: "refused" in d.find_element(By.ID, "signin-error").text)

        # Alice signs in and lands on the live map; the robots are drawn once they report.
        start = time.monotonic()
        self.sign_in(d, "Alice Example")
        self.wait(d, EC.presence_of_element_located((By.CSS_SELECTOR, "g.robot[data-x]")), 60)
        self.measured["map_usable_after_sign_in_s"] = round(time.monotonic() - start, 3)
        # The map page again, now that the robots report: navigation to the first robot drawn.
        d.get(self.fleet.url + "map.html")
        self.wait(d, EC.presence_of_element_located((By.CSS_SELECTOR, "g.robot[data-x]")), 30)
        self.measured["map_page_ms"] = d.execute_script(
            "const n = performance.getEntriesByType('navigation')[0]; "
            "return {interactive: n.domInteractive, loaded: n.loadEventEnd, first_robot_drawn: window.__firstDraw};")
        time.sleep(3)
        rate = d.find_element(By.ID, "rate").text
        self.measured["map_updates"] = rate
        self.assertGreaterEqual(float(rate.split()[0]), 5.0, rate)

        # Books a delivery; the robot that got it.
        task, robot = self.book(d, "DeliverObject", "7405", **{"from": "kitchen", "object": "coffee"})
        self.shot(d, "book-desktop")

        # On the Gantt chart, with a planned bar.
        d.get(self.fleet.url + "schedule.html")
        self.wait(d, EC.presence_of_element_located((By.CSS_SELECTOR, f"#gantt g[data-task='{task}'] rect.planned")), 30)
        self.shot(d, "schedule-desktop")

        # Its robot moves on the map: the drawn position changes.
        d.get(self.fleet.url + "map.html")
        marker = (By.CSS_SELECTOR, f"g.robot[data-robot='{robot}'][data-x]")
        self.wait(d, EC.presence_of_element_located(marker), 30)
        first = (d.find_element(*marker).get_attribute("data-x"), d.find_element(*marker).get_attribute("data-y"))
        def moved(d):
            el = d.find_element(*marker)
            x, y = float(el.get_attribute("data-x")), float(el.get_attribute("data-y"))
            return abs(x - float(first[0])) + abs(y - float(first[1])) > 5
        self.wait(d, moved, 60)
        d.find_element(By.CSS_SELECTOR, f"#robot-list button[data-robot='{robot}']").click()
        self.wait(d, lambda d: f"Robot {robot}" in d.find_element(By.ID, "details-title").text)
        self.wait(d, lambda d: f"task {task}" in d.find_element(By.ID, "details-body").text, 20)
        self.shot(d, "map-desktop")

        # Alice cancels her delivery from My tasks while its robot is on its way.
        d.get(self.fleet.url + "tasks.html")
        self.assertFalse(d.find_element(By.ID, "filters").is_displayed())  # everyone's tasks: administrators only
        self.wait(d, EC.element_to_be_clickable((By.CSS_SELECTOR, f"button[data-cancel='{task}']"))).click()
        self.wait(d, lambda d: f"Task {task} cancelled" in d.find_element(By.ID, "tasks-message").text)
        self.wait(d, lambda d: d.find_element(By.CSS_SELECTOR, f"tr[data-task='{task}'] td.status-cancelled"))

        # A hostile message is shown as text, never run.
        # (Two hours ahead: still open when Bob tries to cancel it below.)
        hostile_task, _ = self.book_later(d, "DeliverMessage", "7401", message=HOSTILE)
        d.get(self.fleet.url + "tasks.html")
        row = self.wait(d, EC.presence_of_element_located((By.CSS_SELECTOR, f"tr[data-task='{hostile_task}'] .task-message")))
        self.assertIn('<img src=x onerror="window.__pwned=1">', row.text)
        self.assertIn("<script>", row.text)
        self.assertEqual(d.find_elements(By.CSS_SELECTOR, "#tasks img, #tasks script"), [])
        self.assertIsNone(d.execute_script("return window.__pwned;"))
        self.shot(d, "tasks-desktop")

        # Bob is refused Alice's task.
        bob = self.new_browser()
        self.sign_in(bob, "Bob Example")
        refused = self.api(bob, "DELETE", f"tasks/{hostile_task}")
        self.assertEqual(refused["status"], 403, refused)
        self.assertEqual(refused["body"]["error"]["status"], "unauthorized")
        bobs_task, _ = self.book_later(bob, "GoToLocation", "7412")

        # An administrator cancels Bob's from everyone's tasks.
        admin = self.new_browser()
        self.sign_in(admin, "Test Admin")
        admin.get(self.fleet.url + "tasks.html?scope=all")
        self.wait(admin, EC.element_to_be_clickable((By.CSS_SELECTOR, f"button[data-cancel='{bobs_task}']"))).click()
        self.wait(admin, lambda a: f"Task {bobs_task} cancelled" in a.find_element(By.ID, "tasks-message").text)
        self.shot(admin, "tasks-all-desktop")
        admin.get(self.fleet.url + "admin.html")
        self.wait(admin, lambda a: len(a.find_elements(By.CSS_SELECTOR, "#users tbody tr")) >= 3)
        self.wait(admin, lambda a: len(a.find_elements(By.CSS_SELECTOR, "#audit tbody tr")) >= 1)
        self.assertIn("cancel", admin.find_element(By.ID, "audit").text)
        self.shot(admin, "admin-desktop")

        # Every page at a phone's width.
        phone = self.new_browser(390, 844)
        phone.get(self.fleet.url)
        self.wait(phone, EC.element_to_be_clickable((By.ID, "signin-button")))
        self.shot(phone, "signin-phone")
        self.sign_in(phone, "Test Admin")
        for page, ready in (("map", "g.robot[data-x]"), ("book", "#book-button"), ("tasks", "#tasks tbody tr"),
                            ("schedule", "#gantt line"), ("admin", "#users tbody tr")):
            phone.get(self.fleet.url + page + ".html")
            self.wait(phone, EC.presence_of_element_located((By.CSS_SELECTOR, ready)), 30)
            time.sleep(0.5)
            width = phone.execute_script("return document.documentElement.scrollWidth")
            wide = phone.execute_script(
                "return [...document.querySelectorAll('body *')].filter(e => e.getBoundingClientRect().right > innerWidth + 1)"
                ".slice(-5).map(e => e.tagName + '#' + e.id + '.' + e.className + ' ' + Math.round(e.getBoundingClientRect().right));")
            self.assertEqual(phone.execute_script("return innerWidth"), 390)
            self.assertLessEqual(width, 390, f"{page} is {width} px wide on a 390 px phone: {wide}")
            self.shot(phone, page + "-phone")

        # The server goes away: the open page says so, and recovers by itself when it is back.
        d.get(self.fleet.url + "map.html")
        self.wait(d, EC.presence_of_element_located((By.CSS_SELECTOR, "g.robot[data-x]")))
        self.assertFalse(d.find_element(By.ID, "banner").is_displayed())
        self.fleet.kill("server")
        self.wait(d, lambda d: d.find_element(By.ID, "banner").is_displayed()
                  and "server does not answer" in d.find_element(By.ID, "banner").text, 30)
        self.shot(d, "map-server-lost-desktop")
        self.fleet.start("server")
        self.wait(d, lambda d: not d.find_element(By.ID, "banner").is_displayed(), 60)

        # No page logged a script error.
        for drv in self.drivers:
            errors = [e for e in drv.get_log("browser") if e["level"] == "SEVERE" and "favicon" not in e["message"]
                      and "/api/v1/" not in e["message"]]
            self.assertEqual(errors, [])


if __name__ == "__main__":
    unittest.main(verbosity=2)

#!/usr/bin/python3
"""The main job's look at the website while the fleet runs: signs in through the JSON API as the
demo account, and checks that the robots' live statuses, their schedules and the tasks come
through cobot-web from the bus (on the secure profile: what identity "web" may read).

    deploy/web-check.py URL USER PASSWORD_FILE ROBOT_COUNT    exit 0 when all came, 1 otherwise"""

import http.cookiejar
import json
import sys
import time
import urllib.request


def main():
    url, user, password_file, robots = sys.argv[1], sys.argv[2], sys.argv[3], int(sys.argv[4])
    with open(password_file) as f:
        password = f.readline().rstrip("\n")
    opener = urllib.request.build_opener(urllib.request.HTTPCookieProcessor(http.cookiejar.CookieJar()))

    def call(path, body=None, csrf=None):
        request = urllib.request.Request(url + "api/v1/" + path, data=None if body is None else json.dumps(body).encode(),
                                         headers={"Content-Type": "application/json", **({"X-CSRF-Token": csrf} if csrf else {})})
        with opener.open(request, timeout=10) as r:
            return json.load(r)

    start = time.monotonic()
    me = call("login", {"user": user, "password": password})
    seen, fleet, scheduled, tasks = [], [], 0, 0
    while time.monotonic() - start < 60:
        live = call("robots")
        seen, fleet = sorted(r["robot"] for r in live["robots"]), live["fleet"]
        scheduled = sum(len(s["tasks"]) for s in call("schedule")["schedules"])
        tasks = len(call("tasks?scope=all")["tasks"])
        if len(seen) >= robots and scheduled and tasks:
            break
        time.sleep(0.5)
    call("logout", {}, me["csrf"])
    ok = len(seen) >= robots and scheduled > 0 and tasks > 0
    missing = sorted(set(fleet) - set(seen))
    print(f"website {url}: signed in as {me['user']}; {len(seen)} robots live, {scheduled} tasks on their schedules, "
          f"{tasks} tasks in all ({'ok' if ok else 'MISSING'})"
          + (f"; no status yet from {', '.join(missing)} of the server's fleet {', '.join(fleet)}" if missing else ""))
    return 0 if ok else 1


if __name__ == "__main__":
    sys.exit(main())

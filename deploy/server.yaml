# An example cobot-server configuration: cobot-server --config deploy/server.yaml
# Keys: server/config.cc (unknown keys are errors); relative paths are relative to this file;
# command-line flags (--data-dir, --map, --users, --smtp, --robot) override or add to it.
server:
  name: cobot-server
  data_dir: ../data            # task database (tasks.sqlite), notices/ spool, logs/
  map: maps/office_floor.yaml
  users: users.yaml
  sim_clock: false             # true: follow the simulator's clock topic
  clearance: 0.35              # metres kept from walls when computing travel times
  speed: 0.5                   # nominal robot speed for travel times, m/s
  booking_budget_ms: 150       # heuristic budget of one booking
  replan_budget_ms: 1000       # exact/automatic re-solve budget
  service_times:
    ask_ms: 20000
    load_ms: 30000
    unload_ms: 30000
    speak_ms: 15000
    telepresence_ms: 900000
    telepresence_fills_window: true
  accounts:
    token_lifetime_h: 12         # how long a sign-in lasts (fleet time)
    dialog_cancel: name          # what a passer-by gives a robot's dialog to cancel: name, pin or off
    login_free_failures: 3       # failed sign-ins in a row before each try waits,
    login_backoff_ms: 2000       #   first this long, twice as long after every further failure,
    login_backoff_max_ms: 900000 #   at most this long
    login_failures_per_window: 20  # failed sign-ins on the whole server within
    login_window_ms: 60000         #   this long, after which every sign-in waits
  robots:
    - id: cobot1
      start: elevator
    - id: cobot2
      start: lobby
  notify:
    from_name: CoBot Fleet
    from_address: cobot@example.org
    spool_dir: notices         # relative to data_dir; used when no SMTP url is set
    max_per_round: 20
    retry: {initial_ms: 30000, factor: 2.0, max_ms: 3600000}
    # smtp: {url: "smtp://127.0.0.1:8025", tls: off, connect_timeout_ms: 2000, timeout_ms: 10000}

# The shipped fleet: cobot-server, the simulator and three robots on the default office floor,
# all on this machine over loopback. `cobot-launch up deploy/fleet/office.yaml`; the format is
# in deploy/fleet/README.md.
name: office
map: ../maps/office_floor.yaml
# data_dir: default $COBOT_DATA_DIR (else ~/.local/share/cobot-fleet)/fleets/office

dds:
  profile: loopback        # one host; udp or discovery_client across hosts
  # domain: default $COBOT_DOMAIN, else 0

server:
  log_level: info
  # users: ../users.yaml     # the accounts (cobotctl login; the demo operator's password: ../demo.password)
  # smtp: smtp://127.0.0.1:2525

sim:
  rate: 1.0
  seed: 1
  # scenario: ../../sim/scenarios/fleet_morning.yaml
  # user: Demo Operator          # the scenario books as this account (deploy/users.yaml)
  # password_file: ../demo.password

web:                       # the booking website: http://127.0.0.1:8080/
  port: 8080

robots:
  - id: cobot1
    start: elevator
  - id: cobot2
    start: lobby
  - id: cobot3
    start: kitchen

restart:
  policy: on-failure
  backoff_initial_ms: 500
  backoff_max_ms: 30000
  stop_grace_ms: 5000

# The office fleet (deploy/fleet/office.yaml) in containers: the same processes cobot-launch
# starts, one per container, on the `udp` DDS profile (containers have separate IPC namespaces,
# so no shared memory) with multicast discovery on the compose network.
#
#   docker-compose -f deploy/compose.yaml up --build     # COBOT_DOMAIN=N to pick the DDS domain
#   docker-compose -f deploy/compose.yaml exec server cobotctl --profile udp ping
#
# Secure (DDS Security, README "A secure fleet"): make the keys with deploy/cobot-keys (identities
# server, sim, cobot1..3, --web web, a client `health` for the server's health check, and one for you), then
#   COBOT_DDS_PROFILE=secure_udp COBOT_KEYS_DIR=$PWD/keys docker-compose -f deploy/compose.yaml up
#
# Same order as cobot-launch: the simulator first (its clock is the fleet's time, which the
# server waits for), then the server, healthy once it answers a ping, then the robots. docker
# restarts a crashed container with its own back-off (restart: on-failure).

x-cobot: &cobot
  image: cobot-fleet:latest
  environment:
    COBOT_DOMAIN: "${COBOT_DOMAIN:-0}"
    COBOT_KEYS: /keys               # read only on the secure profiles
  volumes:
    - "${COBOT_KEYS_DIR:-./keys}:/keys:ro"
  init: true
  restart: on-failure
  stop_grace_period: 5s

services:
  server:
    <<: *cobot
    build:
      context: ..
      dockerfile: deploy/Dockerfile
    command: [cobot-server, --profile, "${COBOT_DDS_PROFILE:-udp}", --data-dir, /data/server, --sim-clock,
              --robot, cobot1@elevator, --robot, cobot2@lobby, --robot, cobot3@kitchen]
    volumes:
      - server-data:/data
      - "${COBOT_KEYS_DIR:-./keys}:/keys:ro"
    depends_on:
      sim:
        condition: service_started
    healthcheck:
      test: [CMD, cobotctl, --profile, "${COBOT_DDS_PROFILE:-udp}", --identity, health, --timeout, "5", ping]
      interval: 10s
      timeout: 8s
      start_period: 20s
      retries: 3

  sim:
    <<: *cobot
    command: [cobot-sim, --profile, "${COBOT_DDS_PROFILE:-udp}", --seed, "1", --rate, "1",
              --robot, cobot1@elevator, --robot, cobot2@lobby, --robot, cobot3@kitchen]

  cobot1:
    <<: *cobot
    command: [cobot-robot, --profile, "${COBOT_DDS_PROFILE:-udp}", --id, cobot1, --start, elevator, --sim-clock, --data-dir, /data]
    depends_on: &robot-depends
      server:
        condition: service_healthy

  cobot2:
    <<: *cobot
    command: [cobot-robot, --profile, "${COBOT_DDS_PROFILE:-udp}", --id, cobot2, --start, lobby, --sim-clock, --data-dir, /data]
    depends_on: *robot-depends

  cobot3:
    <<: *cobot
    command: [cobot-robot, --profile, "${COBOT_DDS_PROFILE:-udp}", --id, cobot3, --start, kitchen, --sim-clock, --data-dir, /data]
    depends_on: *robot-depends

  # The website: listens on every address inside its container, published on the host's
  # loopback only (http://127.0.0.1:8080/); on a secure profile it runs as identity "web".
  web:
    <<: *cobot
    command: [cobot-web, --profile, "${COBOT_DDS_PROFILE:-udp}", --listen, 0.0.0.0, --port, "8080"]
    ports:
      - "127.0.0.1:${COBOT_WEB_PORT:-8080}:8080"
    depends_on: *robot-depends

volumes:
  server-data:

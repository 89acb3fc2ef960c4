# The README's demo: three robots (cobot1@lobby, cobot2@elevator, cobot3@7441 on the server's
# and the simulator's command lines) get a few window bookings of different types; a
# passer-by steps in front of cobot1 on its way, presses Speak, asks what it is doing, gets a
# delivery booked for now on it, and walks away to the lobby. Every task must complete.
# Format: sim/scenarios/README.md.
name: demo
description: Three robots, bookings of four types, an interruption by a passer-by with a NEW_TASK_NOW booking.
seed: 5
duration: 20m

people:
  - id: ana
    place: "7407"

actions:
  - at: 0
    book:
      label: meeting
      type: GoToLocation
      destination: "7405"
      owner: Manuela Veloso
      email: mmv@example.org
      window: {start: "+0s", end: "+12m"}
  - at: +0s
    book:
      label: printout
      type: DeliverObject
      start: the printer room
      destination: "7410"
      object: printout
      owner: Mehdi Samadi
      email: mehdi@example.org
      window: {end: "+12m"}
  - at: +0s
    book:
      label: notice
      type: DeliverMessage
      destination: the lab
      message: The visitors are waiting in the lobby.
      owner: Brian Coltin
      email: brian@example.org
      window: {end: "+12m"}
  - at: +0s
    book:
      label: round
      type: MultiObjectDeliver
      owner: Ana Lima
      email: ana@example.org
      window: {end: "+18m"}
      stops:
        - {place: the kitchen, action: pickup, object: cups}
        - {place: the conference room, action: dropoff, object: cups}
  - at: 15s
    step_in_front: {person: ana, robot: cobot1}
  - at: +10s
    press_speak: {robot: cobot1, person: ana}
  - at: +2s
    say: {robot: cobot1, person: ana, text: "What are you doing?"}
  - at: +5s
    book:
      label: coffee
      type: DeliverObject
      start: the kitchen
      destination: "7407"
      object: coffee
      owner: Ana Lima
      email: ana@example.org
      mode: now
      robot: cobot1
      window: {end: "+12m"}
  # Not back to 7407: she would stand on the coffee's destination, where the robot stops for her.
  - at: +2s
    leave: {person: ana, place: lobby}

expect:
  - reply_contains: {robot: cobot1, phrase: "on my way", by: 1m}
  - task_completes: {label: coffee, by: 14m}
  - task_completes: {label: meeting, by: 16m}
  - task_completes: {label: printout, by: 16m}
  - task_completes: {label: notice, by: 16m}
  - task_completes: {label: round, by: 20m}

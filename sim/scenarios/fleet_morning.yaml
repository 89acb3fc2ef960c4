# A morning of the three-robot fleet: window bookings of every task type handed to the
# scheduler, passers-by walking between rooms, one of them blocking cobot3 for a while.
name: fleet_morning
description: Every task type booked in windows; a blockage that clears.
seed: 3
duration: 30m

people:
  - id: ben
    place: lobby
  - id: chen
    pose: [20, 6.1, 0]
    speed: 1.2

actions:
  - at: 0
    book:
      label: escort
      type: GoToLocation
      destination: "7405"
      owner: Ben Ito
      email: ben@example.org
      window: {start: "+1m", end: "+12m"}
  - at: +0s
    book:
      label: mail
      type: DeliverObject
      start: the printer room
      destination: "7407"
      object: printout
      owner: Ana Lima
      email: ana@example.org
      window: {end: "+15m"}
  - at: +0s
    book:
      label: note
      type: DeliverMessage
      destination: lobby
      message: Lunch is served in the kitchen.
      owner: Chen Wu
      email: chen@example.org
      window: {end: "+20m"}
  - at: +0s
    book:
      label: call
      type: Telepresence
      destination: "7405"
      owner: Manuela Veloso
      email: mmv@example.org
      window: {start: "+10m", end: "+14m"}
  - at: +0s
    book:
      label: round
      type: MultiObjectDeliver
      owner: Ana Lima
      email: ana@example.org
      window: {end: "+25m"}
      stops:
        - {place: the kitchen, action: pickup, object: cups}
        - {place: "7405", action: dropoff, object: cups}
  - at: 30s
    move: {person: ben, place: the kitchen}
  - at: 2m
    step_in_front: {person: chen, robot: cobot3}
  - at: +40s
    leave: chen

expect:
  - task_completes: {label: escort, by: 12m}
  - task_completes: {label: mail, by: 15m}
  - task_completes: {label: note, by: 20m}
  - task_completes: {label: call, by: 15m}
  - task_completes: {label: round, by: 25m}

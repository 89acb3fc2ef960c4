# A passer-by steps in front of cobot1 on its way to the meeting room, asks what it is doing,
# books a coffee delivery for now, and walks away; cobot1 delivers the coffee first and then
# finishes its first task.
name: passerby_interrupts
description: Interruption by dialog (the paper's Algorithm 1) with a NEW_TASK_NOW booking.
seed: 7
duration: 15m

people:
  - id: ana
    place: "7407"

actions:
  - at: 0
    book:
      label: visit
      type: GoToLocation
      destination: "7405"
      owner: Manuela Veloso
      email: mmv@example.org
      window: {start: "+0s", end: "+10m"}
  - at: 20s
    step_in_front: {person: ana, robot: cobot1}
  - at: +5s
    press_speak: {robot: cobot1, person: ana}
  - at: +2s
    say: {robot: cobot1, person: ana, text: "What are you doing?"}
  - at: +5s
    say: {robot: cobot1, person: ana, text: "Bring me a coffee from the kitchen now"}
  - at: +1s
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
      window: {end: "+10m"}
  - at: +3s
    leave: {person: ana, place: lobby}

expect:
  - reply_contains: {robot: cobot1, phrase: "going to", by: 40s}
  - task_completes: {label: coffee, by: 10m}
  - task_completes: {label: visit, by: 14m}
  - reaches_place: {robot: cobot1, place: "7405", by: 14m}

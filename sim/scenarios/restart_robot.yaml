# cobot2's process is killed while it carries out a message delivery and restarted 20 s later;
# it picks its schedule up again (the schedule topic is transient-local) and completes the task.
name: restart_robot
description: A killed robot process restarts and resumes its schedule.
seed: 11

actions:
  - at: 0
    book:
      label: message
      type: DeliverMessage
      destination: elevator
      message: The visitors are waiting at the elevator.
      owner: Ana Lima
      email: ana@example.org
      mode: after_current
      robot: cobot2
      window: {end: "+8m"}
  - at: 15s
    stop_robot: cobot2
  - at: +20s
    restart_robot: cobot2

expect:
  - task_completes: {label: message, by: 8m}
  - reaches_place: {robot: cobot2, place: elevator, by: 8m, within: 0.5}

# Seventh floor of an office building modelled on the Gates Hillman Center (CMU), home of the
# CoBots: two parallel east-west corridors joined at both ends and through the elevator lobby,
# offices along both facades, a core of labs, meeting rooms, kitchen, printer room and restrooms.
# Format: deploy/maps/README.md. x runs east, y north, metres; pose theta in degrees.
name: office_floor
units: metres
clearance: 0.35
walls:
  # building envelope, 60 m x 25 m
  - chain: [[0, 0], [60, 0], [60, 25], [0, 25]]
    closed: true
  # south offices (y 0..5), doors onto the south corridor (y 5..7.25)
  - [0, 5, 0.45, 5]
  - [1.55, 5, 3.95, 5]
  - [5.05, 5, 7.45, 5]
  - [8.55, 5, 12.45, 5]
  - [13.55, 5, 14.45, 5]
  - [15.55, 5, 17.95, 5]
  - [19.05, 5, 21.45, 5]
  - [22.55, 5, 24.95, 5]
  - [26.05, 5, 28.45, 5]
  - [29.55, 5, 31.95, 5]
  - [33.05, 5, 35.45, 5]
  - [36.55, 5, 38.95, 5]
  - [40.05, 5, 42.45, 5]
  - [43.55, 5, 45.95, 5]
  - [47.05, 5, 49.45, 5]
  - [50.55, 5, 52.95, 5]
  - [54.05, 5, 56.45, 5]
  - [57.55, 5, 60, 5]
  - [3.5, 0, 3.5, 5]
  - [7, 0, 7, 5]
  - [14, 0, 14, 5]
  - [17.5, 0, 17.5, 5]
  - [21, 0, 21, 5]
  - [24.5, 0, 24.5, 5]
  - [28, 0, 28, 5]
  - [31.5, 0, 31.5, 5]
  - [35, 0, 35, 5]
  - [38.5, 0, 38.5, 5]
  - [42, 0, 42, 5]
  - [45.5, 0, 45.5, 5]
  - [49, 0, 49, 5]
  - [52.5, 0, 52.5, 5]
  - [56, 0, 56, 5]
  # north offices (y 20..25), doors onto the north corridor (y 17.75..20)
  - [0, 20, 0.45, 20]
  - [1.55, 20, 3.95, 20]
  - [5.05, 20, 7.45, 20]
  - [8.55, 20, 10.95, 20]
  - [12.05, 20, 14.45, 20]
  - [15.55, 20, 17.95, 20]
  - [19.05, 20, 21.45, 20]
  - [22.55, 20, 24.95, 20]
  - [26.05, 20, 28.45, 20]
  - [29.55, 20, 31.95, 20]
  - [33.05, 20, 35.45, 20]
  - [36.55, 20, 38.95, 20]
  - [40.05, 20, 42.45, 20]
  - [43.55, 20, 45.95, 20]
  - [47.05, 20, 49.45, 20]
  - [50.55, 20, 52.95, 20]
  - [54.05, 20, 56.45, 20]
  - [57.55, 20, 60, 20]
  - [3.5, 20, 3.5, 25]
  - [7, 20, 7, 25]
  - [10.5, 20, 10.5, 25]
  - [14, 20, 14, 25]
  - [17.5, 20, 17.5, 25]
  - [21, 20, 21, 25]
  - [24.5, 20, 24.5, 25]
  - [28, 20, 28, 25]
  - [31.5, 20, 31.5, 25]
  - [35, 20, 35, 25]
  - [38.5, 20, 38.5, 25]
  - [42, 20, 42, 25]
  - [45.5, 20, 45.5, 25]
  - [49, 20, 49, 25]
  - [52.5, 20, 52.5, 25]
  - [56, 20, 56, 25]
  # west core (x 2.25..26, y 7.25..17.75): labs and services to the south, offices to the north
  - [2.25, 7.25, 2.7, 7.25]
  - [3.8, 7.25, 8.7, 7.25]
  - [9.8, 7.25, 10.7, 7.25]
  - [11.8, 7.25, 13.7, 7.25]
  - [14.8, 7.25, 16.7, 7.25]
  - [17.8, 7.25, 21.7, 7.25]
  - [22.8, 7.25, 24.075, 7.25]
  - [25.175, 7.25, 26, 7.25]
  - [2.25, 17.75, 2.7, 17.75]
  - [3.8, 17.75, 8.7, 17.75]
  - [9.8, 17.75, 10.7, 17.75]
  - [11.8, 17.75, 14.7, 17.75]
  - [15.8, 17.75, 18.7, 17.75]
  - [19.8, 17.75, 22.7, 17.75]
  - [23.8, 17.75, 26, 17.75]
  - [2.25, 7.25, 2.25, 17.75]
  - [26, 7.25, 26, 17.75]
  - [2.25, 12.5, 26, 12.5]
  - [10.25, 7.25, 10.25, 12.5]
  - [13.25, 7.25, 13.25, 12.5]
  - [16.25, 7.25, 16.25, 12.5]
  - [21.25, 7.25, 21.25, 12.5]
  - [23.625, 7.25, 23.625, 12.5]
  - [10.25, 12.5, 10.25, 17.75]
  - [14.25, 12.5, 14.25, 17.75]
  - [18.25, 12.5, 18.25, 17.75]
  - [22.25, 12.5, 22.25, 17.75]
  # elevator lobby (x 26..34) joins the corridors; two elevator shafts in its middle
  - chain: [[28, 11], [32, 11], [32, 14], [28, 14]]
    closed: true
  - [30, 11, 30, 14]
  # east core (x 34..57.75, y 7.25..17.75)
  - [34, 7.25, 34.45, 7.25]
  - [35.55, 7.25, 40.45, 7.25]
  - [41.55, 7.25, 42.45, 7.25]
  - [43.55, 7.25, 46.45, 7.25]
  - [47.55, 7.25, 50.45, 7.25]
  - [51.55, 7.25, 54.45, 7.25]
  - [55.55, 7.25, 57.75, 7.25]
  - [34, 17.75, 34.45, 17.75]
  - [35.55, 17.75, 39.45, 17.75]
  - [40.55, 17.75, 43.45, 17.75]
  - [44.55, 17.75, 47.45, 17.75]
  - [48.55, 17.75, 51.45, 17.75]
  - [52.55, 17.75, 55.45, 17.75]
  - [56.55, 17.75, 57.75, 17.75]
  - [34, 7.25, 34, 17.75]
  - [57.75, 7.25, 57.75, 17.75]
  - [34, 12.5, 57.75, 12.5]
  - [42, 7.25, 42, 12.5]
  - [46, 7.25, 46, 12.5]
  - [50, 7.25, 50, 12.5]
  - [54, 7.25, 54, 12.5]
  - [39, 12.5, 39, 17.75]
  - [43, 12.5, 43, 17.75]
  - [47, 12.5, 47, 17.75]
  - [51, 12.5, 51, 17.75]
  - [55, 12.5, 55, 17.75]
places:
  # south offices
  - id: "7401"
    name: Office 7401
    kind: office
    pose: [1, 3.8, -90]
  - id: "7403"
    name: Office 7403
    kind: office
    pose: [4.5, 3.8, -90]
  - id: "7405"
    name: Meeting room 7405
    kind: meeting_room
    aliases: [the meeting room]
    pose: [8, 3.8, -90]
  - id: "7407"
    name: Office 7407
    kind: office
    aliases: ["Ana's office", "Ana Lima's office"]
    occupant: Ana Lima
    pose: [15, 3.8, -90]
  - id: "7409"
    name: Office 7409
    kind: office
    aliases: ["Kenji's office", "Kenji Tanaka's office"]
    occupant: Kenji Tanaka
    pose: [18.5, 3.8, -90]
  - id: "7411"
    name: Office 7411
    kind: office
    aliases: ["Priya's office", "Priya Raman's office"]
    occupant: Priya Raman
    pose: [22, 3.8, -90]
  - id: "7413"
    name: Office 7413
    kind: office
    pose: [25.5, 3.8, -90]
  - id: "7415"
    name: Office 7415
    kind: office
    pose: [29, 3.8, -90]
  - id: "7417"
    name: Office 7417
    kind: office
    pose: [32.5, 3.8, -90]
  - id: "7419"
    name: Office 7419
    kind: office
    pose: [36, 3.8, -90]
  - id: "7421"
    name: Office 7421
    kind: office
    pose: [39.5, 3.8, -90]
  - id: "7423"
    name: Office 7423
    kind: office
    pose: [43, 3.8, -90]
  - id: "7425"
    name: Office 7425
    kind: office
    pose: [46.5, 3.8, -90]
  - id: "7427"
    name: Office 7427
    kind: office
    pose: [50, 3.8, -90]
  - id: "7429"
    name: Office 7429
    kind: office
    pose: [53.5, 3.8, -90]
  - id: "7431"
    name: Office 7431
    kind: office
    pose: [57, 3.8, -90]
  # north offices
  - id: "7402"
    name: Office 7402
    kind: office
    aliases: ["Manuela's office", "Manuela Veloso's office"]
    occupant: Manuela Veloso
    pose: [1, 21.2, 90]
  - id: "7404"
    name: Office 7404
    kind: office
    aliases: ["Joydeep's office", "Joydeep Biswas's office"]
    occupant: Joydeep Biswas
    pose: [4.5, 21.2, 90]
  - id: "7406"
    name: Office 7406
    kind: office
    aliases: ["Brian's office", "Brian Coltin's office"]
    occupant: Brian Coltin
    pose: [8, 21.2, 90]
  - id: "7408"
    name: Office 7408
    kind: office
    aliases: ["Stephanie's office", "Stephanie Rosenthal's office"]
    occupant: Stephanie Rosenthal
    pose: [11.5, 21.2, 90]
  - id: "7410"
    name: Office 7410
    kind: office
    aliases: ["Mehdi's office", "Mehdi Samadi's office"]
    occupant: Mehdi Samadi
    pose: [15, 21.2, 90]
  - id: "7412"
    name: Office 7412
    kind: office
    aliases: ["Tom's office", "Tom Kollar's office"]
    occupant: Tom Kollar
    pose: [18.5, 21.2, 90]
  - id: "7414"
    name: Office 7414
    kind: office
    aliases: ["Vittorio's office", "Vittorio Perera's office"]
    occupant: Vittorio Perera
    pose: [22, 21.2, 90]
  - id: "7416"
    name: Office 7416
    kind: office
    aliases: ["Yichao's office", "Yichao Sun's office"]
    occupant: Yichao Sun
    pose: [25.5, 21.2, 90]
  - id: "7418"
    name: Office 7418
    kind: office
    aliases: ["Richard's office", "Richard Wang's office"]
    occupant: Richard Wang
    pose: [29, 21.2, 90]
  - id: "7420"
    name: Office 7420
    kind: office
    aliases: ["Rodrigo's office", "Rodrigo Ventura's office"]
    occupant: Rodrigo Ventura
    pose: [32.5, 21.2, 90]
  - id: "7422"
    name: Office 7422
    kind: office
    pose: [36, 21.2, 90]
  - id: "7424"
    name: Office 7424
    kind: office
    pose: [39.5, 21.2, 90]
  - id: "7426"
    name: Office 7426
    kind: office
    pose: [43, 21.2, 90]
  - id: "7428"
    name: Office 7428
    kind: office
    pose: [46.5, 21.2, 90]
  - id: "7430"
    name: Office 7430
    kind: office
    pose: [50, 21.2, 90]
  - id: "7432"
    name: Office 7432
    kind: office
    pose: [53.5, 21.2, 90]
  - id: "7434"
    name: Office 7434
    kind: office
    pose: [57, 21.2, 90]
  # west core
  - id: "7441"
    name: Robotics lab 7441
    kind: lab
    aliases: [the lab, the robot lab]
    pose: [3.25, 8.45, 90]
  - id: "7443"
    name: Printer room 7443
    kind: printer_room
    aliases: [the printer room, the printer, the copy room]
    pose: [11.25, 8.45, 90]
  - id: "7445"
    name: Storage room 7445
    kind: storage
    aliases: [the storage room]
    pose: [14.25, 8.45, 90]
  - id: "7447"
    name: Kitchen 7447
    kind: kitchen
    aliases: [the kitchen, the kitchenette]
    pose: [17.25, 8.45, 90]
  - id: "7449"
    name: "Women's restroom 7449"
    kind: restroom
    aliases: ["the women's restroom"]
    pose: [22.25, 8.45, 90]
  - id: "7451"
    name: "Men's restroom 7451"
    kind: restroom
    aliases: ["the men's restroom"]
    pose: [24.625, 8.45, 90]
  - id: "7442"
    name: Conference room 7442
    kind: meeting_room
    aliases: [the conference room]
    pose: [3.25, 16.55, -90]
  - id: "7444"
    name: Office 7444
    kind: office
    aliases: ["Omar's office", "Omar Haddad's office"]
    occupant: Omar Haddad
    pose: [11.25, 16.55, -90]
  - id: "7446"
    name: Office 7446
    kind: office
    aliases: ["Lena's office", "Lena Fischer's office"]
    occupant: Lena Fischer
    pose: [15.25, 16.55, -90]
  - id: "7448"
    name: Office 7448
    kind: office
    pose: [19.25, 16.55, -90]
  - id: "7450"
    name: Office 7450
    kind: office
    pose: [23.25, 16.55, -90]
  # east core
  - id: "7453"
    name: Vision lab 7453
    kind: lab
    aliases: [the vision lab]
    pose: [35, 8.45, 90]
  - id: "7455"
    name: Office 7455
    kind: office
    pose: [43, 8.45, 90]
  - id: "7457"
    name: Office 7457
    kind: office
    pose: [47, 8.45, 90]
  - id: "7459"
    name: Office 7459
    kind: office
    pose: [51, 8.45, 90]
  - id: "7461"
    name: Supply closet 7461
    kind: storage
    aliases: [the supply closet]
    pose: [55, 8.45, 90]
  - id: "7452"
    name: Small meeting room 7452
    kind: meeting_room
    aliases: [the small meeting room, the huddle room]
    pose: [35, 16.55, -90]
  - id: "7454"
    name: Office 7454
    kind: office
    aliases: ["David's office", "David Cohen's office"]
    occupant: David Cohen
    pose: [40, 16.55, -90]
  - id: "7456"
    name: Office 7456
    kind: office
    pose: [44, 16.55, -90]
  - id: "7458"
    name: Office 7458
    kind: office
    pose: [48, 16.55, -90]
  - id: "7460"
    name: Office 7460
    kind: office
    pose: [52, 16.55, -90]
  - id: "7462"
    name: Server room 7462
    kind: other
    aliases: [the server room]
    pose: [56, 16.55, -90]
  # elevator lobby
  - id: "elevator"
    name: Elevator lobby
    kind: elevator
    aliases: [the elevator, the elevators, the elevator lobby]
    pose: [30, 10, 90]
  - id: "lobby"
    name: Seventh floor lobby
    kind: lobby
    aliases: [the lobby]
    pose: [30, 15.75, -90]

# An example cobot-robot configuration, every key at its default: cobot-robot --config deploy/robot.yaml
# Keys: robot/core/robot_config_file.cc (unknown keys are errors); command-line flags
# (--pose-source, --ask-timeout, --on-ask-timeout) override it. Times are ms of fleet time unless
# they say wall.
robot:
  pose_source: localization    # localization (scan matching on the map) or odometry
  status_period_ms: 200        # status at least this often (and on every change)
  command_period_ms: 0         # an unchanged velocity command is repeated this often; 0: every tick
  scan_late_after_ms: 100      # a scan older than this counts as late (and is dropped if a newer one came)
  server_timeout_ms: 3000      # wall time a booking or cancel by dialog may take
  executive:
    ask_timeout_ms: 20000      # an unanswered ask ("is this where you wanted me?") waits this long,
    on_ask_timeout: continue   #   then the task goes on (continue) or fails (fail)
    speak_duration_ms: 5000    # a spoken message holds the robot this long
  navigation:
    max_speed: 0.75            # m/s
    max_accel: 0.5             # m/s^2, also the braking at the goal
    max_omega: 1.5             # rad/s
    max_alpha: 3.0             # rad/s^2
    lookahead: 0.4             # m along the path at full speed
    goal_tolerance: 0.05       # m
    heading_tolerance: 0.05    # rad
    robot_radius: 0.25         # m
    side_margin: 0.05          # m either side of the robot that must be free
    min_stop_distance: 0.3     # m kept free ahead even at low speed
    max_decel: 0.5             # m/s^2 braking for an obstacle
    resume_distance: 1.0       # m that must be clear ahead before a stopped robot goes on
    replan_blocked_after_ms: 5000     # a blockage this long is planned around
    stall_after_ms: 30000             # no progress this long: plan again from here,
    max_stall_replans: 3              #   at most this often, then the navigation fails
    give_up_blocked_after_ms: 120000  # blocked this long with no way around: the navigation fails
  localization:
    max_points: 120            # laser points matched per scan
    node_distance: 0.3         # m, a new window node after this much motion,
    node_angle: 0.26           #   or this much turning (rad)
    window_size: 6             # nodes in the sliding window
    initial_xy: 0.5            # m, sigma of a pose given without one (start, set-pose)
    initial_theta: 0.3         # rad
    odom_xy_min: 0.01          # odometry noise: sigma_xy = min + per_m * distance,
    odom_xy_per_m: 0.03
    odom_theta_min: 0.005      #   sigma_theta = min + per_rad * |turn| + per_m * distance
    odom_theta_per_rad: 0.1
    odom_theta_per_m: 0.05
    lost_after_ms: 1000        # without a good match this long: Lost
  dialog:
    listen_timeout_ms: 20000         # nobody speaks
    confirm_timeout_ms: 15000        # no yes or no
    choose_timeout_ms: 15000         # no choice among the places offered
    ask_timeout_ms: 15000            # no answer to a question (a name, a place)
    anything_else_timeout_ms: 10000  # no answer to "anything else?"
    max_dialog_ms: 300000            # a whole dialog session at most,
    session_gap_ms: 30000            #   a dialog begun sooner after one ends continues it,
    rest_after_cap_ms: 300000        #   and after a session reached the cap, no dialog this long
    reprompts: 1                     # times a silent person is asked again
    max_misunderstood: 2             # unusable answers in a row tolerated
    model_threshold: 0.9             # the intent model overrides the grammar when this sure
    clarify_below: 0.75              # a busy robot asks "now, or after?" (or "cancel?") below this
    model_floor: 0.5                 # words the grammar did not understand: the model's intent from this sure
    speak_per_speaker_ms: 3000       # a Speak press taken from one person at most this often,
    speak_overall_ms: 1000           #   and from anybody at most this often
    task_window_ms: 1800000          # a task booked by dialog must be done this long after its start

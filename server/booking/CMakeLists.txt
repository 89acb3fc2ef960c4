# The scheduling agent's core: bookings, cancels, re-plans, schedules per robot.
cobot_library(cobot_booking
  SRCS planning.cc fleet_tracker.cc schedule_publisher.cc booking_service.cc
  DEPS cobot_common cobot_scheduling cobot_store cobot_notify
  PRIVATE_DEPS nlohmann_json::nlohmann_json)

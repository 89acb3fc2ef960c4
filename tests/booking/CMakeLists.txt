# BookingService and Planner against a real TaskStore (temporary file); no DDS.
cobot_test(booking_service_test SRCS booking_service_test.cc DEPS cobot_booking cobot_common SQLite::SQLite3 TIMEOUT 120)
# The booking core's parts on their own: pure, no store.
cobot_test(fleet_tracker_test SRCS fleet_tracker_test.cc DEPS cobot_booking)
cobot_test(schedule_publisher_test SRCS schedule_publisher_test.cc DEPS cobot_booking)

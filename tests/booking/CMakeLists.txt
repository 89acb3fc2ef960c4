# BookingService and Planner against a real TaskStore (temporary file); no DDS.
cobot_test(booking_service_test SRCS booking_service_test.cc DEPS cobot_booking cobot_common SQLite::SQLite3 TIMEOUT 120)

cobot_test(dds_convert_test SRCS convert_test.cc validate_test.cc DEPS cobot_dds)
cobot_test(dds_request_reply_test SRCS request_reply_test.cc DEPS cobot_dds)

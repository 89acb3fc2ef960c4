# Email notices: composition (RFC 5322/MIME), SMTP (libcurl) or spool delivery, outbox dispatch,
# and the mailer thread that runs the dispatch and survives its faults.
cobot_library(cobot_notify
  SRCS message.cc notices.cc spool.cc smtp.cc options.cc dispatcher.cc mailer.cc
  DEPS cobot_store cobot_common
  PRIVATE_DEPS CURL::libcurl)

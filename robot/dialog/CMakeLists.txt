# The dialog core: parser, grounding knowledge base, request handler (the paper's Algorithms 1
# and 2 over a SchedulingAgent seam) and the dialog FSM. Pure: no DDS, time passed in.
cobot_library(cobot_dialog
  SRCS text.cc parser.cc knowledge_base.cc request_handler.cc dialog_manager.cc speak_gate.cc
  DEPS cobot_common
  PRIVATE_DEPS SQLite::SQLite3)

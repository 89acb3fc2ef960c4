cobot_test(dialog_test
  SRCS parser_test.cc knowledge_base_test.cc request_handler_test.cc dialog_manager_test.cc demonstrations_test.cc
       speak_gate_test.cc intent_model_test.cc
  DEPS cobot_dialog
  TIMEOUT 60)
add_dependencies(dialog_test cobot_intent_model)

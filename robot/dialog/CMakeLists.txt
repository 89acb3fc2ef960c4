# The dialog core: parser, grounding knowledge base, request handler (the paper's Algorithms 1
# and 2 over a SchedulingAgent seam), the dialog FSM, and the intent model with its corpus. Pure:
# no DDS, time passed in.
set(COBOT_INTENT_CORPUS ${CMAKE_CURRENT_SOURCE_DIR}/corpus/phrasings.tsv)
set(COBOT_INTENT_MODEL ${PROJECT_BINARY_DIR}/share/intent_model.txt)
cobot_library(cobot_dialog
  SRCS text.cc parser.cc knowledge_base.cc request_handler.cc dialog_manager.cc speak_gate.cc intent_model.cc corpus.cc
  DEPS cobot_common
  PRIVATE_DEPS SQLite::SQLite3)
target_compile_definitions(cobot_dialog PRIVATE COBOT_INTENT_CORPUS="${COBOT_INTENT_CORPUS}"
                                                COBOT_INTENT_MODEL="${COBOT_INTENT_MODEL}")

# The model is trained at build time from the corpus the project ships and the default map.
cobot_executable(cobot-train-intents SRCS train_intents_main.cc DEPS cobot_dialog CLI11::CLI11)
add_custom_command(
  OUTPUT ${COBOT_INTENT_MODEL}
  COMMAND ${CMAKE_COMMAND} -E make_directory ${PROJECT_BINARY_DIR}/share
  COMMAND cobot-train-intents --corpus ${COBOT_INTENT_CORPUS} --map ${PROJECT_SOURCE_DIR}/deploy/maps/office_floor.yaml
          --out ${COBOT_INTENT_MODEL}
  DEPENDS cobot-train-intents ${COBOT_INTENT_CORPUS} ${PROJECT_SOURCE_DIR}/deploy/maps/office_floor.yaml
  COMMENT "Training the dialog's intent model")
add_custom_target(cobot_intent_model ALL DEPENDS ${COBOT_INTENT_MODEL})

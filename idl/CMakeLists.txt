# Wire types: fastddsgen runs at build time, output stays in the build tree (never committed).
set(COBOT_IDL_FILES Common Booking Accounts Fleet Dialog Sim)
set(gen_dir ${CMAKE_CURRENT_BINARY_DIR}/generated)
set(idl_sources)
set(gen_sources)
foreach(idl ${COBOT_IDL_FILES})
  list(APPEND idl_sources ${CMAKE_CURRENT_SOURCE_DIR}/${idl}.idl)
  foreach(suffix "" PubSubTypes TypeObject)
    list(APPEND gen_sources ${gen_dir}/${idl}${suffix}.cxx)
  endforeach()
endforeach()
# One command for all files: an IDL that includes another regenerates it, so two commands
# would write the same outputs.
add_custom_command(
  OUTPUT ${gen_sources}
  COMMAND ${CMAKE_COMMAND} -E make_directory ${gen_dir} ${gen_dir}.tmp
  # -t: fastddsgen's preprocessed files otherwise go to /tmp/<name>.idl.cc, which two builds
  # running at once (two checkouts, CI beside a developer) overwrite in each other's hands.
  COMMAND ${FASTDDSGEN} -replace -cs -typeobject -t ${gen_dir}.tmp -d ${gen_dir} -I ${CMAKE_CURRENT_SOURCE_DIR} ${idl_sources}
  DEPENDS ${idl_sources}
  COMMENT "fastddsgen: generating wire types"
  VERBATIM)
add_library(cobot_idl STATIC ${gen_sources})
target_include_directories(cobot_idl SYSTEM PUBLIC ${gen_dir})
target_link_libraries(cobot_idl PUBLIC fastrtps fastcdr)
set_target_properties(cobot_idl PROPERTIES UNITY_BUILD ON UNITY_BUILD_BATCH_SIZE 16)

# cobot-sim: the world (pure core), scenario files, and later the DDS adapter and main.
foreach(part world scenario dds)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${part}/CMakeLists.txt)
    add_subdirectory(${part})
  endif()
endforeach()

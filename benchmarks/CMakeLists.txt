# Benchmarks: each folder has its own; figures go to benchmarks/RESULTS.md.
foreach(area scheduling booking localization navigation dialog fleet)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${area}/CMakeLists.txt)
    add_subdirectory(${area})
  endif()
endforeach()

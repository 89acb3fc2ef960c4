# cobot-server: scheduling/ (pure solver core), store/ (SQLite), booking/, notify/, dds/, main.
foreach(part scheduling store notify booking dds)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${part}/CMakeLists.txt)
    add_subdirectory(${part})
  endif()
endforeach()

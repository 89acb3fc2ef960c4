# Unit tests of the pure cores, DDS integration tests and end-to-end tests.
# Each area has its own folder; see cobot_test() for the per-binary DDS domain ids.
foreach(area layering common map scheduling store notify dds booking accounts server sim simproc robot navigation localization
             dialog deploy security fuzz e2e web)
  add_subdirectory(${area})
endforeach()

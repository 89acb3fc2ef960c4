# Benchmarks: each folder has its own; figures go to benchmarks/RESULTS.md.
foreach(area scheduling booking localization navigation dialog fleet)
  add_subdirectory(${area})
endforeach()

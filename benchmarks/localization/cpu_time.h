// CPU time of the calling thread, for the localization benchmarks' time per scan: the machine
// is shared, and wall time would count the other processes' work too.
#pragma once

#include <ctime>

namespace cobot::localization::bench {

inline double threadCpuMs() {
  timespec t{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
  return static_cast<double>(t.tv_sec) * 1e3 + static_cast<double>(t.tv_nsec) * 1e-6;
}

}  // namespace cobot::localization::bench

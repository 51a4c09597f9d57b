#pragma once

#include <time.h>

namespace graspless {

// CPU seconds consumed by the calling thread: what the paper's "CPU time" measures, unaffected by
// other threads of a parallel bench.
inline double thread_cpu_seconds() {
  timespec now{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &now);
  return static_cast<double>(now.tv_sec) + 1e-9 * static_cast<double>(now.tv_nsec);
}

}  // namespace graspless

#pragma once

#include <atomic>
#include <functional>

namespace graspless {

// Runs task(0) ... task(count - 1) on `jobs` threads (the calling thread is one of them), handing
// out indices in order. A task returns false to stop its thread (it was cancelled mid-way). No new
// task starts once `cancel` is set or a task has thrown; the first exception is rethrown here after
// every thread has joined, so a failing task never reaches std::terminate and its message reaches
// the caller. The one pool behind bench and regress.
void run_in_parallel(int count, int jobs, const std::function<bool(int index)>& task,
                     const std::atomic<bool>* cancel = nullptr);

}  // namespace graspless

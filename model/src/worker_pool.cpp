#include "graspless/model/worker_pool.hpp"

#include <algorithm>
#include <exception>
#include <mutex>
#include <system_error>
#include <thread>
#include <vector>

namespace graspless {

void run_in_parallel(int count, int jobs, const std::function<bool(int index)>& task,
                     const std::atomic<bool>* cancel) {
  if (count <= 0) return;
  std::atomic<int> next{0};
  std::atomic<bool> failed{false};
  std::mutex failure_mutex;
  std::exception_ptr failure;
  const auto worker = [&] {
    while (!failed.load() && !(cancel != nullptr && cancel->load())) {
      const int index = next.fetch_add(1);
      if (index >= count) return;
      try {
        if (!task(index)) return;
      } catch (...) {
        const std::lock_guard<std::mutex> lock(failure_mutex);
        if (!failure) failure = std::current_exception();
        failed.store(true);
        return;
      }
    }
  };
  const int threads_wanted = std::clamp(jobs, 1, count);
  std::vector<std::thread> threads;
  threads.reserve(static_cast<std::size_t>(threads_wanted - 1));
  try {
    for (int j = 1; j < threads_wanted; ++j) threads.emplace_back(worker);
  } catch (const std::system_error&) {
    // The system would not start another thread: the ones running finish the work.
  }
  worker();
  for (std::thread& thread : threads) thread.join();
  if (failure) std::rethrow_exception(failure);
}

}  // namespace graspless

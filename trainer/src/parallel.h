// Fixed-partition parallel loop for the trainer. The work is a fixed list of chunks; threads take
// chunks dynamically, but each chunk is computed by one thread into its own slot, so results
// reduced in chunk order are the same for any thread count.
#pragma once

#include <algorithm>
#include <atomic>
#include <cstddef>
#include <exception>
#include <thread>
#include <vector>

namespace anfis::trainer::internal {

// Calls fn(chunk) for every chunk in [0, num_chunks), on up to num_threads threads including the
// caller. If any call throws, the exception of the lowest-numbered failing chunk is rethrown.
template <typename Fn>
void ParallelFor(size_t num_chunks, int num_threads, const Fn& fn) {
  const size_t workers = std::min(num_chunks, static_cast<size_t>(std::max(1, num_threads)));
  if (workers <= 1) {
    for (size_t c = 0; c < num_chunks; ++c) fn(c);
    return;
  }
  std::atomic<size_t> next{0};
  std::vector<std::exception_ptr> errors(num_chunks);
  auto work = [&]() {
    for (size_t c = next.fetch_add(1); c < num_chunks; c = next.fetch_add(1)) {
      try {
        fn(c);
      } catch (...) {
        errors[c] = std::current_exception();
      }
    }
  };
  std::vector<std::thread> threads;
  threads.reserve(workers - 1);
  for (size_t t = 1; t < workers; ++t) threads.emplace_back(work);
  work();
  for (std::thread& t : threads) t.join();
  for (const std::exception_ptr& e : errors) {
    if (e) std::rethrow_exception(e);
  }
}

}  // namespace anfis::trainer::internal

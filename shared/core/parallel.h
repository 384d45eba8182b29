// Run independent pieces of work at the same time where threads exist.
// Natively the pieces run on their own threads (this machine class has two
// cores); in a WebAssembly build without pthreads they run one after the
// other, so the core stays portable and results are identical either way.
#pragma once

#include <functional>
#include <vector>

#if !defined(__EMSCRIPTEN__) || defined(__EMSCRIPTEN_PTHREADS__)
#include <thread>
#define BF_HAVE_THREADS 1
#endif

namespace bf {

inline void parallelInvoke(const std::vector<std::function<void()>>& tasks) {
#ifdef BF_HAVE_THREADS
  if (tasks.size() > 1 && std::thread::hardware_concurrency() > 1) {
    std::vector<std::thread> threads;
    for (size_t i = 1; i < tasks.size(); ++i) threads.emplace_back(tasks[i]);
    tasks[0]();
    for (auto& t : threads) t.join();
    return;
  }
#endif
  for (const auto& t : tasks) t();
}

}  // namespace bf

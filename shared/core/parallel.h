// Run independent pieces of work at the same time where threads exist.
// Natively the pieces run on their own threads (this machine class has two
// cores); in a WebAssembly build without pthreads they run one after the
// other, so the core stays portable and results are identical either way.
#pragma once

#include <atomic>
#include <exception>
#include <functional>
#include <vector>

#if !defined(__EMSCRIPTEN__) || defined(__EMSCRIPTEN_PTHREADS__)
#include <thread>
#define BF_HAVE_THREADS 1
#endif

namespace bf {

// The most threads the project's loops use: the cores unless set (by the CLI from BRAINFOREST_THREADS, a
// test, a benchmark).  Every result must be the same at any setting: the byte-identity tests run the stages at
// 1 and at 8 and compare the files (tests/native/test_*_cli.cpp "SameBytes").
inline std::atomic<unsigned>& threadLimit() {
  static std::atomic<unsigned> limit{0};  // 0: the cores
  return limit;
}
inline void setThreadLimit(unsigned threads) { threadLimit() = threads; }

// How many threads may run at once: 1 without threads.
inline unsigned threadCount() {
#ifdef BF_HAVE_THREADS
  const unsigned set = threadLimit().load();
  if (set > 0) return set;
  const unsigned cores = std::thread::hardware_concurrency();
  return cores < 1 ? 1 : cores;
#else
  return 1;
#endif
}

// Every task runs to its end; an exception thrown in one (std::bad_alloc, a CGAL precondition) is caught on
// its thread and the first one, in task order, is rethrown here on the caller's thread once all have
// finished: an exception never escapes a worker (which would call std::terminate) and never leaves threads
// unjoined.
inline void parallelInvoke(const std::vector<std::function<void()>>& tasks) {
  std::vector<std::exception_ptr> errors(tasks.size());
  auto guarded = [&](size_t i) {
    try {
      tasks[i]();
    } catch (...) {
      errors[i] = std::current_exception();
    }
  };
#ifdef BF_HAVE_THREADS
  if (tasks.size() > 1 && threadCount() > 1) {
    std::vector<std::thread> threads;
    for (size_t i = 1; i < tasks.size(); ++i) threads.emplace_back(guarded, i);
    guarded(0);
    for (auto& t : threads) t.join();
  } else
#endif
  {
    for (size_t i = 0; i < tasks.size(); ++i) guarded(i);
  }
  for (const auto& e : errors)
    if (e) std::rethrow_exception(e);
}

// How many pieces parallelRanges splits work into: the threads (at most 8), 1 without threads.
inline unsigned parallelParts() {
  const unsigned threads = threadCount();
  return threads > 8 ? 8 : threads;
}

// Splits [0, n) into parallelParts() contiguous ranges and runs body(begin, end, part) on each at once.
inline void parallelRanges(size_t n, const std::function<void(size_t, size_t, unsigned)>& body) {
  const unsigned parts = parallelParts();
  std::vector<std::function<void()>> tasks;
  for (unsigned p = 0; p < parts; ++p) tasks.push_back([&, p] { body(n * p / parts, n * (p + 1) / parts, p); });
  parallelInvoke(tasks);
}

// body(i) for every i in [0, n), the range split over the cores; body must be safe to run concurrently.
inline void parallelFor(size_t n, const std::function<void(size_t)>& body) {
  parallelRanges(n, [&](size_t begin, size_t end, unsigned) {
    for (size_t i = begin; i < end; ++i) body(i);
  });
}

// body(i) for every i in [0, n), each core taking the next index as it finishes one: for few items of very
// unequal cost (gyri, borders), where equal ranges leave one core idle.
inline void parallelForDynamic(size_t n, const std::function<void(size_t)>& body) {
  std::atomic<size_t> next{0};
  std::vector<std::function<void()>> tasks(parallelParts(), [&] {
    for (size_t i; (i = next.fetch_add(1)) < n;) {
      try {
        body(i);
      } catch (...) {
        next = n;  // the others stop at their current item
        throw;
      }
    }
  });
  parallelInvoke(tasks);
}

}  // namespace bf

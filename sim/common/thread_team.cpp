#include "common/thread_team.h"

#include <algorithm>

#if defined(__x86_64__) || defined(__i386__)
#include <immintrin.h>
#define TUMBLE_PAUSE() _mm_pause()
#else
#define TUMBLE_PAUSE() ((void)0)
#endif

namespace tumble {

ThreadTeam::ThreadTeam(int threads) : size_(std::max(1, threads)) {
  threads_.reserve(static_cast<std::size_t>(size_ - 1));
  for (int m = 1; m < size_; ++m) threads_.emplace_back([this, m] { worker(m); });
}

ThreadTeam::~ThreadTeam() {
  if (threads_.empty()) return;
  stopping_.store(true, std::memory_order_release);
  start_.fetch_add(1, std::memory_order_release);
  start_.notify_all();
  for (auto& t : threads_) t.join();
}

void ThreadTeam::wait_for_change(const std::atomic<std::uint32_t>& word, std::uint32_t seen) {
  for (int i = 0; i < spin_iterations; ++i) {
    if (word.load(std::memory_order_acquire) != seen) return;
    TUMBLE_PAUSE();
  }
  while (word.load(std::memory_order_acquire) == seen) word.wait(seen, std::memory_order_acquire);
}

void ThreadTeam::barrier() {
  const std::uint32_t generation = generation_.load(std::memory_order_acquire);
  if (arrived_.fetch_add(1, std::memory_order_acq_rel) + 1 == static_cast<std::uint32_t>(size_)) {
    arrived_.store(0, std::memory_order_relaxed);
    generation_.fetch_add(1, std::memory_order_release);
    generation_.notify_all();
    return;
  }
  wait_for_change(generation_, generation);
}

void ThreadTeam::worker(int member) {
  std::uint32_t seen = 0;
  while (true) {
    wait_for_change(start_, seen);
    seen = start_.load(std::memory_order_acquire);
    if (stopping_.load(std::memory_order_acquire)) return;
    task_(task_data_, member);
    barrier();
  }
}

} // namespace tumble

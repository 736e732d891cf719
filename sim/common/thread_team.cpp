#include "common/thread_team.h"

#include <algorithm>

#if defined(__x86_64__) || defined(__i386__)
#include <immintrin.h>
#define TUMBLE_PAUSE() _mm_pause()
#else
#define TUMBLE_PAUSE() ((void)0)
#endif

namespace tumble {

namespace {
constexpr std::uint64_t job_closed = std::uint64_t{1} << 31;
constexpr std::uint64_t job_inside_mask = job_closed - 1;
} // namespace

ThreadTeam::ThreadTeam(int threads) : size_(std::max(1, threads)), share_(new Share[static_cast<std::size_t>(size_)]) {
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

// Publishes the job (generation + 1, open) and wakes the members.
void ThreadTeam::open_job() {
  const std::uint64_t generation = (job_.load(std::memory_order_relaxed) >> 32) + 1;
  job_.store(generation << 32, std::memory_order_release);
  start_.fetch_add(1, std::memory_order_release);
  start_.notify_all();
}

// The member's own share first, then what is left of the others' (a member the scheduler has
// parked does not hold its share up).
void ThreadTeam::take_chunks(int member) {
  for (int k = 0; k < size_; ++k) {
    Share& share = share_[(member + k) % size_];
    for (std::size_t c; (c = share.next.fetch_add(1, std::memory_order_acq_rel)) < share.end;) {
      job_work_(job_data_, c);
      if (chunks_done_.fetch_add(1, std::memory_order_acq_rel) + 1 == job_chunks_) chunks_done_.notify_all();
    }
  }
}

// Waits for every chunk, then closes the job once no member is inside it (a member enters only an
// open job, so after this none can touch the job's work again).
void ThreadTeam::finish_job() {
  for (std::uint32_t done; (done = chunks_done_.load(std::memory_order_acquire)) < job_chunks_;) {
    bool changed = false;
    for (int i = 0; i < spin_iterations && !changed; ++i) {
      changed = chunks_done_.load(std::memory_order_acquire) != done;
      TUMBLE_PAUSE();
    }
    if (!changed) chunks_done_.wait(done, std::memory_order_acquire);
  }
  for (std::uint64_t s = job_.load(std::memory_order_acquire);;) {
    if ((s & job_inside_mask) == 0) {
      if (job_.compare_exchange_weak(s, s | job_closed, std::memory_order_acq_rel)) break;
    } else {
      std::this_thread::yield();
      s = job_.load(std::memory_order_acquire);
    }
  }
}

// Trial: 64 steps shared, 64 solo (the first step of each stage is not timed: it may carry a
// neighbour build or a sort), then run the faster way. A way that wins by more than 30 % (an
// idle machine, or one with another process on a core) is tried again after 8192 steps,
// anything closer after 1024; a trial costs at most 64 steps at the slower rate.
void ThreadTeam::step_done() {
  if (size_ == 1) return;
  const auto now = std::chrono::steady_clock::now();
  const double seconds = std::chrono::duration<double>(now - last_step_).count();
  last_step_ = now;
  if (solo_) ++solo_steps_;
  const bool timed = stage_steps_ > 0;
  ++stage_steps_;
  switch (stage_) {
  case Stage::trial_shared:
    if (timed) shared_s_ += seconds;
    if (stage_steps_ > trial_steps) stage_ = Stage::trial_solo, solo_ = true, stage_steps_ = 0, solo_s_ = 0;
    break;
  case Stage::trial_solo:
    if (timed) solo_s_ += seconds;
    if (stage_steps_ > trial_steps) {
      solo_ = solo_s_ < shared_s_;
      run_steps_ = shared_s_ * 1.3 < solo_s_ || solo_s_ * 1.3 < shared_s_ ? 8192 : 1024;
      stage_ = Stage::run, stage_steps_ = 0;
    }
    break;
  case Stage::run:
    if (stage_steps_ >= run_steps_) stage_ = Stage::trial_shared, solo_ = false, stage_steps_ = 0, shared_s_ = 0;
    break;
  }
}

void ThreadTeam::worker(int member) {
  std::uint32_t seen = 0;
  while (true) {
    wait_for_change(start_, seen);
    seen = start_.load(std::memory_order_acquire);
    if (stopping_.load(std::memory_order_acquire)) return;
    // Enter the job if it is still open, take chunks, leave.
    std::uint64_t s = job_.load(std::memory_order_acquire);
    bool inside = false;
    while (!(s & job_closed) && !(inside = job_.compare_exchange_weak(s, s + 1, std::memory_order_acq_rel))) {
    }
    if (inside) {
      take_chunks(member);
      job_.fetch_sub(1, std::memory_order_acq_rel);
    }
  }
}

} // namespace tumble

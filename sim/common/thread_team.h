#pragma once
// A fixed team of threads for the core's parallel phases. A phase is a job of fixed chunks (a
// chunk's result does not depend on which thread ran it, so runs are bitwise reproducible for a
// given thread count); whichever member is free takes the next chunk. Each member first takes the
// chunks of its own share (member m of n: the m-th n-th of them, so the same beads come back to
// the same core's caches from phase to phase and step to step), then helps with the others'.
//
// Why not OpenMP: libgomp's threads spin at every barrier for up to ~300 000 iterations before
// they sleep, that policy (OMP_WAIT_POLICY) can only be chosen before the program starts, and a
// parallel region waits for every thread. On a busy machine a spinning thread burns the core
// that the thread it waits for needs: a 2-thread run fell 20 times below the 1-thread rate with
// one other process on a 2-core machine. Here
//   - a waiting member sleeps (futex, through C++20 atomic waits) after a short spin;
//   - a job never waits for a member that is not running, only for chunks being worked on;
//   - the team times itself (step_done() after each time step): now and then it runs a few steps
//     solo (the caller takes every chunk, the others sleep) and keeps whichever way was faster,
//     so with another process on one core 2 threads do not run below 1. Chunks give the same
//     sums either way, so this changes no result.
#include <atomic>
#include <chrono>
#include <cstdint>
#include <memory>
#include <thread>
#include <type_traits>
#include <vector>

namespace tumble {

class ThreadTeam {
public:
  explicit ThreadTeam(int threads);
  ~ThreadTeam();
  ThreadTeam(const ThreadTeam&) = delete;
  ThreadTeam& operator=(const ThreadTeam&) = delete;

  int size() const { return size_; }

  // Runs work(chunk) for chunk = 0 .. chunks-1, each chunk once, taken by whichever member is
  // free (the caller is one), and returns when every chunk is done. Work must not throw.
  template <class Work> void run_chunks(std::size_t chunks, Work&& work) {
    if (size_ == 1 || chunks <= 1 || solo_) {
      for (std::size_t c = 0; c < chunks; ++c) work(c);
      return;
    }
    job_work_ = [](void* f, std::size_t c) { (*static_cast<std::remove_reference_t<Work>*>(f))(c); };
    job_data_ = const_cast<void*>(static_cast<const void*>(&work));
    job_chunks_ = chunks;
    for (int m = 0; m < size_; ++m) {
      share_[m].next.store(block_begin(chunks, static_cast<std::size_t>(m), static_cast<std::size_t>(size_)), std::memory_order_relaxed);
      share_[m].end = block_begin(chunks, static_cast<std::size_t>(m) + 1, static_cast<std::size_t>(size_));
    }
    chunks_done_.store(0, std::memory_order_relaxed);
    open_job();
    take_chunks(0);
    finish_job();
  }

  // Called once per time step: the self-timing that picks solo or shared running (below).
  void step_done();
  bool running_solo() const { return solo_; }
  std::uint64_t solo_steps() const { return solo_steps_; }

  // Splits [0, n) into `members` contiguous blocks: the start of block `member`.
  static std::size_t block_begin(std::size_t n, std::size_t member, std::size_t members) { return n * member / members; }


private:
  static constexpr int spin_iterations = 20000;

  void worker(int member);
  void open_job();
  void take_chunks(int member);
  void finish_job();
  static void wait_for_change(const std::atomic<std::uint32_t>& word, std::uint32_t seen);

  int size_;
  std::vector<std::thread> threads_;
  // The job: its work, and the job word [generation:32][closed:1][members inside:31].
  void (*job_work_)(void*, std::size_t) = nullptr;
  void* job_data_ = nullptr;
  std::size_t job_chunks_ = 0;
  alignas(64) std::atomic<std::uint32_t> start_{0}; // bumped per job: members sleep on it
  alignas(64) std::atomic<std::uint64_t> job_{std::uint64_t{1} << 31}; // generation 0, closed
  // Each member's share of the job's chunks: the next one not taken, and the end.
  struct alignas(64) Share {
    std::atomic<std::size_t> next{0};
    std::size_t end = 0;
  };
  std::unique_ptr<Share[]> share_;
  alignas(64) std::atomic<std::uint32_t> chunks_done_{0};
  std::atomic<bool> stopping_{false};
  // Self-timing (the caller's only): a trial of `trial_steps` shared and as many solo, then
  // `run_steps` the faster way; a clear win for sharing makes the next trial come later.
  static constexpr int trial_steps = 64;
  enum class Stage { trial_shared, trial_solo, run } stage_ = Stage::trial_shared;
  bool solo_ = false;
  int stage_steps_ = 0, run_steps_ = 2048;
  double shared_s_ = 0, solo_s_ = 0;
  std::chrono::steady_clock::time_point last_step_ = std::chrono::steady_clock::now();
  std::uint64_t solo_steps_ = 0;
};

} // namespace tumble

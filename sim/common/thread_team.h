#pragma once
// A fixed team of threads that runs one task at a time on all its members, with barriers that
// spin briefly and then sleep (futex, through C++20 atomic waits).
//
// Why not OpenMP: libgomp's threads spin at every barrier for up to ~300 000 iterations before
// they sleep, and that policy (OMP_WAIT_POLICY) can only be chosen before the program starts.
// On a busy machine a spinning thread burns the core that the thread it waits for needs, and a
// time step has several barriers: a 2-thread run fell 20 times below the 1-thread rate with one
// other process on a 2-core machine. Here a waiting member gives its core away after about
// `spin_iterations` pause instructions (tens of microseconds), so a step never waits for a
// scheduler time slice on a thread that is only spinning.
#include <atomic>
#include <cstdint>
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

  // Runs task(member) for member = 0 .. size()-1, member 0 on the calling thread, and returns when
  // every member has finished. Tasks may call barrier(); they must not throw.
  template <class Task> void run(Task&& task) {
    if (size_ == 1) {
      task(0);
      return;
    }
    task_ = [](void* f, int member) { (*static_cast<std::remove_reference_t<Task>*>(f))(member); };
    task_data_ = const_cast<void*>(static_cast<const void*>(&task));
    start_.fetch_add(1, std::memory_order_release);
    start_.notify_all();
    task(0);
    barrier();
  }

  // Runs work(chunk) for chunk = 0 .. chunks-1, each chunk once, taken by whichever member is
  // free (a member slowed by another process takes fewer). Returns when all are done.
  template <class Work> void run_chunks(std::size_t chunks, Work&& work) {
    if (size_ == 1) {
      for (std::size_t c = 0; c < chunks; ++c) work(c);
      return;
    }
    next_chunk_.store(0, std::memory_order_relaxed);
    run([&](int) {
      for (std::size_t c; (c = next_chunk_.fetch_add(1, std::memory_order_relaxed)) < chunks;) work(c);
    });
  }

  // Every member waits here until all have arrived (only inside run()).
  void barrier();

  // Splits [0, n) into size() contiguous blocks: the block of `member`.
  static std::size_t block_begin(std::size_t n, int member, int members) {
    return n * static_cast<std::size_t>(member) / static_cast<std::size_t>(members);
  }

private:
  static constexpr int spin_iterations = 20000;
  void worker(int member);
  static void wait_for_change(const std::atomic<std::uint32_t>& word, std::uint32_t seen);

  int size_;
  std::vector<std::thread> threads_;
  void (*task_)(void*, int) = nullptr;
  void* task_data_ = nullptr;
  alignas(64) std::atomic<std::uint32_t> start_{0};
  alignas(64) std::atomic<std::uint32_t> arrived_{0};
  alignas(64) std::atomic<std::uint32_t> generation_{0};
  std::atomic<bool> stopping_{false};
  alignas(64) std::atomic<std::size_t> next_chunk_{0};
};

} // namespace tumble

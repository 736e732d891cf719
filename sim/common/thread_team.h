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
    // start_ = 2 * jobs + (1 for a chunked job): members tell the two kinds apart by it.
    start_.store(((start_.load(std::memory_order_relaxed) >> 1) + 1) << 1, std::memory_order_release);
    start_.notify_all();
    task(0);
    barrier();
  }

  // Runs work(chunk) for chunk = 0 .. chunks-1, each chunk once, taken by whichever member is
  // free, and returns when every chunk is done. Unlike run(), it does not wait for members that
  // are not running: a member descheduled by another process (a busy machine) is not waited
  // for unless it holds a chunk, and a member that wakes late finds the job closed.
  template <class Work> void run_chunks(std::size_t chunks, Work&& work) {
    if (size_ == 1 || chunks <= 1) {
      for (std::size_t c = 0; c < chunks; ++c) work(c);
      return;
    }
    job_work_ = [](void* f, std::size_t c) { (*static_cast<std::remove_reference_t<Work>*>(f))(c); };
    job_data_ = const_cast<void*>(static_cast<const void*>(&work));
    job_chunks_ = chunks;
    next_chunk_.store(0, std::memory_order_relaxed);
    chunks_done_.store(0, std::memory_order_relaxed);
    open_job();
    take_chunks();
    finish_job();
  }

  // Every member waits here until all have arrived (only inside run()).
  void barrier();

  // Splits [0, n) into size() contiguous blocks: the block of `member`.
  static std::size_t block_begin(std::size_t n, std::size_t member, std::size_t members) {
    return n * member / members;
  }

private:
  static constexpr int spin_iterations = 20000;
  void worker(int member);
  void open_job();
  void take_chunks();
  void finish_job();
  static void wait_for_change(const std::atomic<std::uint32_t>& word, std::uint32_t seen);

  int size_;
  std::vector<std::thread> threads_;
  void (*task_)(void*, int) = nullptr;
  void* task_data_ = nullptr;
  alignas(64) std::atomic<std::uint32_t> start_{0};
  alignas(64) std::atomic<std::uint32_t> arrived_{0};
  alignas(64) std::atomic<std::uint32_t> generation_{0};
  std::atomic<bool> stopping_{false};
  // Chunked jobs: the job word is [generation:32][closed:1][members inside:31].
  void (*job_work_)(void*, std::size_t) = nullptr;
  void* job_data_ = nullptr;
  std::size_t job_chunks_ = 0;
  alignas(64) std::atomic<std::uint64_t> job_{std::uint64_t{1} << 31}; // generation 0, closed
  alignas(64) std::atomic<std::size_t> next_chunk_{0};
  alignas(64) std::atomic<std::uint32_t> chunks_done_{0};
};

} // namespace tumble

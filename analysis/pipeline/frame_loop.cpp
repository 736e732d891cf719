// The analyses' one frame loop (pipeline/frame_loop.h).
#include "pipeline/frame_loop.h"

#include <condition_variable>
#include <exception>
#include <mutex>
#include <thread>

namespace tumble {
namespace {

// Reads the chosen frames one ahead, in a thread of its own. Errors in the reader thread are
// handed over and rethrown by next().
class FramePrefetcher {
public:
  FramePrefetcher(const LogReader& log, const std::vector<std::size_t>& frames, FrameFields fields)
      : log_(log), frames_(frames), fields_(fields), angles_(log.drum_angle()),
        worker_([this] { run(); }) {}
  ~FramePrefetcher() {
    {
      std::lock_guard<std::mutex> lock(mutex_);
      stop_ = true;
    }
    changed_.notify_all();
    worker_.join();
  }
  FramePrefetcher(const FramePrefetcher&) = delete;
  FramePrefetcher& operator=(const FramePrefetcher&) = delete;

  void next(LoggedFrame& frame) {
    std::unique_lock<std::mutex> lock(mutex_);
    changed_.wait(lock, [&] { return ready_ || error_; });
    if (error_)
      std::rethrow_exception(error_);
    std::swap(frame, ahead_);
    ready_ = false;
    changed_.notify_all();
  }

private:
  void read(std::size_t f, LoggedFrame& into) const {
    into.frame = f, into.time_s = log_.times()[f], into.drum_angle_rad = angles_[f];
    log_.read_position(f, into.position);
    log_.read_temperature(f, into.temperature);
    if (fields_.wall_contact) {
      log_.read_wall_contact_time(f, into.wall_contact_time);
      log_.read_wall_contact_episodes(f, into.wall_contact_episodes);
    }
    if (fields_.wall_heat)
      log_.read_wall_heat_received(f, into.wall_heat_received);
  }
  void run() {
    LoggedFrame frame;
    for (std::size_t f : frames_) {
      try {
        read(f, frame);
      } catch (...) {
        std::lock_guard<std::mutex> lock(mutex_);
        error_ = std::current_exception();
        changed_.notify_all();
        return;
      }
      std::unique_lock<std::mutex> lock(mutex_);
      changed_.wait(lock, [&] { return !ready_ || stop_; });
      if (stop_)
        return;
      std::swap(ahead_, frame);
      ready_ = true;
      changed_.notify_all();
    }
  }
  const LogReader& log_;
  const std::vector<std::size_t>& frames_;
  const FrameFields fields_;
  const std::vector<double> angles_; // read before the worker starts: it alone reads the log after
  std::mutex mutex_;
  std::condition_variable changed_;
  LoggedFrame ahead_;
  bool ready_ = false, stop_ = false;
  std::exception_ptr error_;
  std::thread worker_; // last: starts once the rest is set up
};

} // namespace

void for_each_frame(const LogReader& log, const std::vector<std::size_t>& frames,
                    FrameFields fields, const std::function<void(const LoggedFrame&)>& take) {
  if (frames.empty())
    return;
  FramePrefetcher prefetch(log, frames, fields);
  LoggedFrame frame;
  for (std::size_t k = 0; k < frames.size(); ++k) {
    prefetch.next(frame);
    take(frame);
  }
}

} // namespace tumble

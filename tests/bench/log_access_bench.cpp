// Benchmark (run by scripts/bench, never a test): how long a log takes to give one frame, and the
// temperature of every frame, against reading every position. With one chunk per frame and
// field, one frame costs about 1/frames of a field, and temperatures never touch positions.
#include <chrono>
#include <cstdio>

#include "common/error.h"
#include "log/log_reader.h"

int main(int argc, char** argv) {
  if (argc != 2) {
    std::fprintf(stderr, "usage: log_access_bench LOG.h5\n");
    return 2;
  }
  try {
    using Clock = std::chrono::steady_clock;
    auto seconds = [](Clock::time_point a) { return std::chrono::duration<double>(Clock::now() - a).count(); };
    auto t0 = Clock::now();
    const tumble::LogReader log(argv[1]);
    const double open_s = seconds(t0);
    const std::size_t frames = log.frame_count();
    std::vector<float> v;
    t0 = Clock::now();
    log.read_position(frames / 2, v);
    log.read_temperature(frames / 2, v);
    const double one_s = seconds(t0);
    t0 = Clock::now();
    for (std::size_t f = 0; f < frames; ++f) log.read_temperature(f, v);
    const double temps_s = seconds(t0);
    t0 = Clock::now();
    for (std::size_t f = 0; f < frames; ++f) log.read_position(f, v);
    const double pos_s = seconds(t0);
    std::printf("%zu frames of %zu beads: open %.4f s; one frame (position + temperature) %.5f s; "
                "temperature of every frame %.3f s; position of every frame %.3f s\n",
                frames, log.particle_count(), open_s, one_s, temps_s, pos_s);
  } catch (const tumble::InputError& e) {
    std::fprintf(stderr, "log_access_bench: %s\n", e.what());
    return 1;
  }
  return 0;
}

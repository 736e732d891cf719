// libFuzzer target: the log reader over mutated small logs. Every bad input must end in an
// InputError (one clear line); any other exception, a crash or a sanitizer report is a bug.
#include <cstdint>
#include <cstdio>
#include <fstream>
#include <string>
#include <unistd.h>

#include "common/error.h"
#include "log/log_reader.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static const std::string path = "/tmp/tumble-fuzz-" + std::to_string(getpid()) + ".h5";
  {
    std::ofstream out(path, std::ios::binary | std::ios::trunc);
    out.write(reinterpret_cast<const char*>(data), static_cast<std::streamsize>(size));
  }
  try {
    tumble::LogReader log(path);
    std::vector<float> v;
    for (std::size_t f = 0; f < log.frame_count() && f < 8; ++f) {
      log.read_position(f, v);
      log.read_temperature(f, v);
    }
    for (std::size_t f = 0; f < log.frame_count(tumble::LogGroup::settling) && f < 4; ++f)
      log.read_position(f, v, tumble::LogGroup::settling);
    log.drum_angle();
    log.wall_heat();
    log.contacts();
    log.dataset_sizes();
  } catch (const tumble::InputError&) {
  }
  return 0;
}

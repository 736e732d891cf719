#pragma once
// The shared shape of our three programs' main(): CLI11 parsing, `--version`, and one clear line
// on stderr with a non-zero exit for every failure (command line 2, bad input 1, internal 3).
#include <CLI/CLI.hpp>

#include <exception>
#include <functional>
#include <iostream>
#include <string>

#include "common/error.h"
#include "tumble/version.h"

namespace tumble {

// Whether this CPU runs the instructions the core was compiled for (TUMBLE_CORE_ISA). This
// file is compiled with the programs' own flags (the baseline), never with the core's.
inline bool cpu_runs_core() {
#if defined(__GNUC__) && defined(__x86_64__)
  __builtin_cpu_init();
  return __builtin_cpu_supports(TUMBLE_CORE_ISA);
#else
  return true;
#endif
}

// `silent` (when given and true at the time of a failure): the failure's line is left to another
// process (an MPI run's ranks other than rank 0, before the ranks start: rank 0 reports the same).
inline int run_program(const std::string& name, CLI::App& app, int argc, char** argv,
                       const std::function<int()>& body, const std::function<bool()>& silent = {}) {
  std::ostream null_stream(nullptr);
  auto err = [&]() -> std::ostream& { return silent && silent() ? null_stream : std::cerr; };
  if (!cpu_runs_core()) {
    std::cerr << name << ": this build's core uses " TUMBLE_CORE_ISA " instructions, which this CPU lacks; rebuild it "
              << "on this machine (cmake -DTUMBLE_ISA=auto) or for an older level (-DTUMBLE_ISA=x86-64-v3)\n";
    return 2;
  }
  app.set_version_flag("--version", name + " (tumble) " + version_string + " (core: " TUMBLE_CORE_ISA ")");
  try {
    try {
      app.parse(argc, argv);
    } catch (const CLI::CallForHelp& e) {
      return app.exit(e);
    } catch (const CLI::CallForAllHelp& e) {
      return app.exit(e);
    } catch (const CLI::CallForVersion& e) {
      return app.exit(e);
    } catch (const CLI::ParseError& e) {
      err() << name << ": " << e.what() << " (see " << name << " --help)\n";
      return 2;
    }
    return body();
  } catch (const InputError& e) {
    err() << name << ": " << e.what() << "\n";
    return 1;
  } catch (const std::exception& e) {
    err() << name << ": internal error: " << e.what() << "\n";
    return 3;
  }
}

} // namespace tumble

#pragma once
// The shared shape of our three programs' main(): CLI11 parsing, `--version`, and one clear line
// on stderr with a non-zero exit for every failure (command line 2, bad input 1, internal 3).
#include <CLI/CLI.hpp>

#include <cerrno>
#include <cstring>
#include <exception>
#include <functional>
#include <iostream>
#include <string>

#include "common/error.h"
#include "common/numbers.h"
#include "common/text_escape.h"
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

// The one number parser (common/numbers.h) as CLI11's check of a numeric option: the whole text a
// finite number within lo..hi ("nan" and "inf" refused, which CLI11's own ranges let through).
inline CLI::Validator finite_number_in(double lo, double hi) {
  return CLI::Validator(
      [lo, hi](std::string& text) {
        try {
          parse_number(text, "value", lo, hi);
        } catch (const InputError& e) {
          return std::string(e.what()).substr(6); // "value " dropped: CLI11 names the option
        }
        return std::string();
      },
      "NUMBER in " + short_number(lo) + ".." + short_number(hi));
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
    // --help and --version print to standard output: a failed write there (>/dev/full) is an error.
    auto printed = [&](const CLI::Error& e) {
      const int status = app.exit(e);
      std::cout.flush();
      if (!std::cout) {
        err() << name << ": standard output: cannot write the " << (dynamic_cast<const CLI::CallForVersion*>(&e) ? "version" : "help")
              << " (" << std::strerror(errno ? errno : EIO) << ")\n";
        return 1;
      }
      return status;
    };
    try {
      app.parse(argc, argv);
    } catch (const CLI::CallForHelp& e) {
      return printed(e);
    } catch (const CLI::CallForAllHelp& e) {
      return printed(e);
    } catch (const CLI::CallForVersion& e) {
      return printed(e);
    } catch (const CLI::ParseError& e) {
      err() << name << ": " << terminal_line(e.what()) << " (see " << name << " --help)\n";
      return 2;
    }
    return body();
  } catch (const InputError& e) {
    err() << name << ": " << terminal_line(e.what()) << "\n";
    return 1;
  } catch (const std::exception& e) {
    err() << name << ": internal error: " << terminal_line(e.what()) << "\n";
    return 3;
  }
}

} // namespace tumble

// tumble-analyze: reads logs (never the simulator) and recomputes MSI, TSI and TSI'.
#include <iostream>

#include "common/program.h"
#include "info/log_info.h"
#include "log/log_reader.h"

int main(int argc, char** argv) {
  CLI::App app{"tumble-analyze: segregation indices (MSI, TSI, TSI') from tumble logs"};
  app.require_subcommand(1);
  std::string info_log;
  CLI::App* info = app.add_subcommand("info", "frames, time span, particles, populations, fields, sizes, case");
  info->add_option("log", info_log, "log file (HDF5)")->required();
  return tumble::run_program("tumble-analyze", app, argc, argv, [&] {
    if (info->parsed()) {
      const tumble::LogReader log(info_log);
      tumble::print_log_info(std::cout, log);
      return 0;
    }
    return 2;
  });
}

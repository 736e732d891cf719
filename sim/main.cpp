// tumble-sim: runs a case (insert, settle, tumble) and writes its particle log.
#include <iostream>

#include "case/case_loader.h"
#include "case/case_report.h"
#include "common/program.h"

int main(int argc, char** argv) {
  CLI::App app{"tumble-sim: DEM of beads in a rotating, baffled, contact-heated drum"};
  std::string case_path;
  std::vector<std::string> overrides;
  bool check = false;
  app.add_option("case", case_path, "case file (TOML)")->required();
  app.add_option("--set", overrides, "override a case key, KEY=VALUE (repeatable)");
  app.add_flag("--check", check, "validate the case and print it resolved, with derived values");
  return tumble::run_program("tumble-sim", app, argc, argv, [&] {
    const tumble::Case c = tumble::load_case_file(case_path, overrides);
    if (check) {
      tumble::print_case_report(std::cout, c);
      return 0;
    }
    throw tumble::InputError("running a case is not built yet; use --check");
  });
}

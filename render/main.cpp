// tumble-render: headless images of a log's frames (VTK into an OSMesa context).
#include "common/program.h"

int main(int argc, char** argv) {
  CLI::App app{"tumble-render: headless images of the drum cross-section from a tumble log"};
  std::string log;
  app.add_option("log", log, "log file (HDF5)")->required();
  return tumble::run_program("tumble-render", app, argc, argv, [&]() -> int {
    throw tumble::InputError("rendering is not built yet");
  });
}

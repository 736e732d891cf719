// tumble-sim: runs a case (insert, settle, tumble) and writes its particle log.
#include <cerrno>
#include <cstring>
#include <iostream>

#include "case/case_loader.h"
#include "case/case_report.h"
#include "common/program.h"
#include "common/numbers.h"
#include "common/output_path.h"
#include "core/pair_tables.h"
#include "core/run.h"
#include "log/checkpoint_file.h"
#include "log/log_writer.h"
#include "common/machine.h"
#include "common/safe_files.h"
#if TUMBLE_MPI
#include <memory>
#include <thread>

#include "parallel/mpi_domain.h"
#endif

int main(int argc, char** argv) {
#if TUMBLE_MPI
  // Under mpirun each rank runs this program: every rank parses, loads and checks the case alike
  // (so bad input stops them all with the same line, printed by rank 0), then steps its part.
  tumble::MpiSession mpi(argc, argv);
  const bool not_first_rank = mpi.rank() != 0;
  std::unique_ptr<tumble::MpiDomain> domain;
  double rebalance_threshold = 1.1;
#endif
  // Before the ranks start together every rank meets the same failure (the same command line,
  // case and files): rank 0 says it and all exit; after, a rank may fail alone and says why.
  std::function<bool()> quiet_errors;
#if TUMBLE_MPI
  quiet_errors = [&] { return not_first_rank && !(domain && domain->started()); };
#endif
  CLI::App app{"tumble-sim: DEM of beads in a rotating, baffled, contact-heated drum"};
  std::string case_path;
  std::vector<std::string> overrides;
  bool check = false;
  tumble::RunOptions options;
  std::string resume;
  app.add_option("case", case_path, "case file (TOML)");
  app.add_option("--resume", resume, "continue the run logged in LOG.h5 from its latest good checkpoint");
  app.add_option("--set", overrides, "override a case key, KEY=VALUE (repeatable)");
  app.add_flag("--check", check, "validate the case and print it resolved, with derived values");
  app.add_option("--out", options.log_path, "log file to write (HDF5); an .xmf file is written beside it");
  app.add_flag("--force", options.overwrite, "overwrite an existing log");
  std::string duration;
  app.add_option("--duration", duration, "simulated seconds after settling (default: the case's)");
  app.add_option("--threads", options.threads, "threads of the core's team (default: all cores the process may use)")->check(CLI::Range(1, 1024));
  app.add_flag("--quiet", options.quiet, "no progress lines");
#if TUMBLE_MPI
  app.add_option("--rebalance-threshold", rebalance_threshold,
                 "under mpirun: make the sub-domains anew when the most beads on a rank exceed the mean by this factor")
      ->check(CLI::Range(1.0001, 100.0));
#endif
  std::string command_line;
  for (int i = 0; i < argc; ++i) command_line += (i ? " " : "") + std::string(argv[i]);
  options.command_line = command_line;
  // Under mpirun: the link to the other ranks, made once the command line and case are good.
  auto decompose = [&] {
#if TUMBLE_MPI
    if (mpi.size() > 1) {
      domain = std::make_unique<tumble::MpiDomain>(MPI_COMM_WORLD, rebalance_threshold);
      options.domain = domain.get();
      if (mpi.rank() != 0) options.quiet = true;
      if (options.threads == 0) // the node's cores shared among its ranks
        options.threads = static_cast<int>(std::max(1u, std::thread::hardware_concurrency() / static_cast<unsigned>(mpi.ranks_on_this_node())));
    }
#endif
  };
  const int status = tumble::run_program("tumble-sim", app, argc, argv, [&] {
    // More threads than the CPUs this process may use only wait on one another (1 024 on 2 cores
    // never finished a step): refused.
    if (options.threads > tumble::usable_cpus())
      throw tumble::InputError("--threads " + std::to_string(options.threads) + ": this machine lets tumble-sim use " +
                               std::to_string(tumble::usable_cpus()) + " CPUs; give at most that many threads");
    if (!duration.empty()) options.duration_s = tumble::parse_number(duration, "--duration", 0, 1e7);
    if (!resume.empty()) {
      if (!case_path.empty() || !overrides.empty() || check || !options.log_path.empty() || options.overwrite)
        throw tumble::InputError("--resume LOG.h5 takes only --duration, --threads and --quiet (the case is the log's own)");
      options.log_path = resume;
      decompose();
      return tumble::resume_run(options);
    }
    if (case_path.empty()) throw tumble::InputError("a case file is required (tumble-sim CASE.toml ...), or --resume LOG.h5");
    const tumble::Case c = tumble::load_case_file(case_path, overrides);
    if (check) {
      tumble::print_case_report(std::cout, c);
      if (c.heat.enabled) tumble::print_softened_modulus_factors(std::cout, c);
      std::cout.flush();
      if (!std::cout) throw tumble::InputError("standard output: cannot write the case report (" + std::string(std::strerror(errno ? errno : EIO)) + ")");
      return 0;
    }
    if (options.log_path.empty()) throw tumble::InputError("--out LOG.h5 is required to run a case (or use --check)");
    // The log and its sidecar are outputs: neither may be the case, nor each other, and each
    // replaces an existing file only with --force.
    const std::string sidecar = tumble::xdmf_path_of(options.log_path);
    if (tumble::same_file(sidecar, options.log_path))
      throw tumble::InputError("--out " + options.log_path + ": a log cannot be named .xmf (its XDMF sidecar is " + sidecar + ")");
    tumble::check_output_path("--out", options.log_path, {case_path}, options.overwrite);
    tumble::check_output_path("--out (its XDMF sidecar)", sidecar, {case_path}, options.overwrite);
    tumble::WriterLock::refuse_if_held(options.log_path, "--out " + options.log_path);
    // Its checkpoints are outputs too: those of an earlier run go only with --force, and a file
    // with a checkpoint's name that is not one (the case itself, say) never.
    for (const auto& e : tumble::list_checkpoints(options.log_path))
      if (tumble::same_file(e.path, case_path))
        throw tumble::InputError("--out " + options.log_path + ": the case " + case_path + " has the name of one of its checkpoints; "
                                 "rename the case or choose another log name");
    tumble::check_checkpoints_replaceable(options.log_path, options.overwrite, "--out");
    decompose();
    return tumble::run_case(c, options);
  }, quiet_errors);
#if TUMBLE_MPI
  // A failure once the ranks were stepping together may have left the others waiting in a
  // collective call: end them all (a stop signal's 130/143 is every rank's, and ends cleanly).
  if (domain && domain->started() && status != 0 && status != 130 && status != 143) mpi.abort(status);
#endif
  return status;
}

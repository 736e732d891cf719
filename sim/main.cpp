// tumble-sim: runs a case (insert, settle, tumble) and writes its particle log. The command
// line fills SimCommand; dispatch() checks it and runs one of --check, a run, --resume.
#include <malloc.h>
#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <iostream>

#include "case/case_keys.h"
#include "case/case_loader.h"
#include "case/case_report.h"
#include "case/heat_variants.h"
#include "common/machine.h"
#include "common/numbers.h"
#include "common/output_path.h"
#include "common/program.h"
#include "common/safe_files.h"
#include "core/pair_mixing.h"
#include "core/run.h"
#include "core/run_parameters.h"
#include "log/checkpoint_file.h"
#include "log/log_writer.h"
#if TUMBLE_MPI
#include <memory>
#include <thread>

#include "parallel/mpi_domain.h"
#endif

namespace {

// What the command line asks for.
struct SimCommand {
  std::string case_path;
  std::vector<std::string> overrides, variants;
  std::string variants_file;
  bool check = false, case_keys = false;
  std::string resume, duration;
  double rebalance_threshold = 1.1;
  tumble::RunOptions run;
};

void add_options(CLI::App& app, SimCommand& c) {
  app.add_option("case", c.case_path, "case file (TOML)");
  app.add_option("--resume", c.resume, "continue the run logged in LOG.h5 from its latest good checkpoint");
  app.add_option("--set", c.overrides, "override a case key, KEY=VALUE (repeatable)");
  app.add_option("--variant", c.variants,
                 "a heat variant riding on the run's trajectory, NAME:KEY=VALUE[,KEY=VALUE...] of heat-only keys (repeatable)");
  app.add_option("--variants-file", c.variants_file,
                 "heat variants from a file: one NAME:KEY=VALUE[,KEY=VALUE...] a line (blank lines and # comments skipped), "
                 "added to the case's and --variant's");
  app.add_flag(
      "--check", c.check,
      "validate the case and print it resolved, with derived values and the defaults it took");
  app.add_flag("--case-keys", c.case_keys,
               "print every case key (type, unit, default, bounds, heat-only, doc) as markdown: "
               "docs/case-keys.md");
  app.add_option("--out", c.run.log_path, "log file to write (HDF5); an .xmf file is written beside it");
  app.add_flag("--force", c.run.overwrite, "overwrite an existing log");
  app.add_option("--duration", c.duration, "simulated seconds after settling (default: the case's)");
  app.add_option("--threads", c.run.threads, "threads of the core's team (default: all cores the process may use)")
      ->check(CLI::Range(1, 1024));
  app.add_flag("--quiet", c.run.quiet, "no progress lines");
  app.add_flag("--profile", c.run.profile, "after the run, each rank's wall time per phase of the step (ms per step)");
#if TUMBLE_MPI
  app.add_option("--rebalance-threshold", c.rebalance_threshold,
                 "under mpirun: make the sub-domains anew when the most beads on a rank exceed the mean by this factor")
      ->check(tumble::finite_number_in(1.0001, 100.0));
#endif
}

// --variants-file: its lines as --variant options, each checked where it stands (FILE: line N: ...).
void read_variants_file(const std::string& path, std::vector<std::string>& variants) {
  const std::string text = tumble::read_regular_file(path, "variants file", 1u << 20);
  std::size_t line_number = 0, start = 0;
  while (start < text.size()) {
    std::size_t end = text.find('\n', start);
    if (end == std::string::npos) end = text.size();
    std::string line = text.substr(start, end - start);
    start = end + 1, ++line_number;
    const auto first = line.find_first_not_of(" \t\r"), last = line.find_last_not_of(" \t\r");
    if (first == std::string::npos || line[first] == '#') continue;
    line = line.substr(first, last - first + 1);
    try {
      tumble::parse_variant_option(line);
    } catch (const tumble::InputError& e) {
      throw tumble::InputError("--variants-file " + path + ": line " + std::to_string(line_number) + ": " + e.what());
    }
    variants.push_back(line);
  }
  if (variants.size() > tumble::max_heat_variants)
    throw tumble::InputError("--variants-file " + path + ": " + std::to_string(variants.size()) + " heat variants with --variant's; at most " +
                             std::to_string(tumble::max_heat_variants));
}

// --check: the case resolved, with derived values, on standard output.
int print_check(const tumble::Case& c, const tumble::RunParameters& resolved) {
  tumble::print_case_report(std::cout, c);
  for (const auto& v : resolved.heat_variants) {
    std::cout << "heat variant " << v.name << ":";
    for (const auto& o : v.overrides) std::cout << " " << o;
    std::cout << "\n";
  }
  if (c.heat.enabled) tumble::print_softened_modulus_factors(std::cout, c);
  const std::vector<std::string> defaults = tumble::defaults_taken(c.effective_toml);
  std::cout << "defaults taken (keys the case leaves out, docs/case-keys.md):"
            << (defaults.empty() ? " none" : "") << "\n";
  for (const std::string& d : defaults)
    std::cout << "  " << d << "\n";
  std::cout.flush();
  if (!std::cout)
    throw tumble::InputError("standard output: cannot write the case report (" + std::string(std::strerror(errno ? errno : EIO)) + ")");
  return 0;
}

// The log, its sidecar and its checkpoints are outputs: none may be the case, nor each other,
// and each replaces an existing file only with --force (a file with a checkpoint's name that is
// not one, the case itself say, never).
void check_run_outputs(const SimCommand& c) {
  const std::string& log = c.run.log_path;
  if (log.empty()) throw tumble::InputError("--out LOG.h5 is required to run a case (or use --check)");
  const std::string sidecar = tumble::xdmf_path_of(log);
  if (tumble::same_file(sidecar, log))
    throw tumble::InputError("--out " + log + ": a log cannot be named .xmf (its XDMF sidecar is " + sidecar + ")");
  tumble::check_output_path("--out", log, {c.case_path}, c.run.overwrite);
  tumble::check_output_path("--out (its XDMF sidecar)", sidecar, {c.case_path}, c.run.overwrite);
  for (const auto& e : tumble::list_checkpoints(log))
    if (tumble::same_file(e.path, c.case_path))
      throw tumble::InputError("--out " + log + ": the case " + c.case_path + " has the name of one of its checkpoints; "
                               "rename the case or choose another log name");
  tumble::check_checkpoints_replaceable(log, c.run.overwrite, "--out");
}

// `decompose` makes the link to the other ranks under mpirun, once the command line and case are good.
int dispatch(SimCommand& c, const std::function<void()>& decompose) {
  // More threads than the CPUs this process may use only wait on one another (1 024 on 2 cores
  // never finished a step): refused.
  if (c.run.threads > tumble::usable_cpus())
    throw tumble::InputError("--threads " + std::to_string(c.run.threads) + ": this machine lets tumble-sim use " +
                             std::to_string(tumble::usable_cpus()) + " CPUs; give at most that many threads");
  if (c.case_keys) {
    if (!c.case_path.empty() || !c.resume.empty() || c.check || !c.run.log_path.empty())
      throw tumble::InputError(
          "--case-keys takes no case, --resume, --check or --out: it prints the key table alone");
    std::cout << tumble::case_keys_markdown();
    std::cout.flush();
    if (!std::cout)
      throw tumble::InputError("standard output: cannot write the key table (" +
                               std::string(std::strerror(errno ? errno : EIO)) + ")");
    return 0;
  }
  if (!c.duration.empty()) c.run.duration_s = tumble::parse_number(c.duration, "--duration", 0, 1e7);
  if (!c.resume.empty()) {
    if (!c.case_path.empty() || !c.overrides.empty() || !c.variants.empty() || !c.variants_file.empty() || c.check || !c.run.log_path.empty() || c.run.overwrite)
      throw tumble::InputError("--resume LOG.h5 takes only --duration, --threads, --quiet and --profile (the case is the log's own)");
    c.run.log_path = c.resume;
    decompose();
    return tumble::resume_run(c.run);
  }
  if (c.case_path.empty()) throw tumble::InputError("a case file is required (tumble-sim CASE.toml ...), or --resume LOG.h5");
  if (!c.variants_file.empty()) read_variants_file(c.variants_file, c.variants);
  const tumble::Case loaded = tumble::load_case_file(c.case_path, c.overrides, c.variants);
  if (c.check) return print_check(loaded, tumble::resolve_run(loaded));
  check_run_outputs(c);
  decompose();
  return tumble::run_case(loaded, c.run);
}

// The command line's size, bounded before anything starts (MPI's singleton start passes it on to
// a helper, which a system cannot exec past about 128 KiB: E2BIG, in Open MPI's words): one line.
constexpr std::size_t max_command_line_bytes = 64 * 1024;
bool command_line_fits(int argc, char** argv) {
  std::size_t bytes = 0;
  for (int i = 0; i < argc; ++i) bytes += std::strlen(argv[i]) + 1;
  if (bytes <= max_command_line_bytes) return true;
  // Under mpirun every rank meets it: the first says it.
  const char* rank = std::getenv("OMPI_COMM_WORLD_RANK");
  if (!rank) rank = std::getenv("PMI_RANK");
  if (!rank || std::string(rank) == "0")
    std::cerr << "tumble-sim: the command line is " << bytes << " bytes, more than the " << max_command_line_bytes
              << " it may be: give many overrides in the case file and many heat variants with --variants-file FILE\n";
  return false;
}

std::string command_line_of(int argc, char** argv) {
  std::string line;
  for (int i = 0; i < argc; ++i) line += (i ? " " : "") + std::string(argv[i]);
  return line;
}

} // namespace

int main(int argc, char** argv) {
  // Blocks of 4 MiB and more (a frame's fields, a checkpoint's records) are mapped on their own
  // and go back to the system when freed, instead of glibc raising its threshold to the largest
  // freed block and keeping such blocks in the heap. Setting it turns glibc's trim threshold from
  // dynamic to fixed at 128 kB, which gave the heap's top back at every neighbour-list build and
  // faulted it in again (the 2-rank flow's redistribution 0.16 -> 0.24 ms a step): 32 MiB.
  mallopt(M_MMAP_THRESHOLD, 4 << 20);
  mallopt(M_TRIM_THRESHOLD, 32 << 20);
  if (!command_line_fits(argc, argv)) return 2;
  SimCommand command;
  command.run.command_line = command_line_of(argc, argv);
  CLI::App app{"tumble-sim: DEM of beads in a rotating, baffled, contact-heated drum"};
  add_options(app, command);
  // Before the ranks start together every rank meets the same failure (the same command line,
  // case and files): rank 0 says it and all exit; after, a rank may fail alone and says why.
  std::function<bool()> quiet_errors;
  std::function<void()> decompose = [] {};
#if TUMBLE_MPI
  // Under mpirun each rank runs this program: every rank parses, loads and checks the case alike
  // (so bad input stops them all with the same line, printed by rank 0), then steps its part.
  tumble::MpiSession mpi(argc, argv);
  std::unique_ptr<tumble::MpiDomain> domain;
  quiet_errors = [&] { return mpi.rank() != 0 && !(domain && domain->started()); };
  decompose = [&] {
    if (mpi.size() <= 1) return;
    domain = std::make_unique<tumble::MpiDomain>(MPI_COMM_WORLD, command.rebalance_threshold);
    command.run.domain = domain.get();
    if (mpi.rank() != 0) command.run.quiet = true;
    if (command.run.threads == 0) // the node's cores shared among its ranks
      command.run.threads =
          static_cast<int>(std::max(1u, std::thread::hardware_concurrency() / static_cast<unsigned>(mpi.ranks_on_this_node())));
  };
#endif
  const int status = tumble::run_program("tumble-sim", app, argc, argv, [&] { return dispatch(command, decompose); }, quiet_errors);
#if TUMBLE_MPI
  // A failure once the ranks were stepping together may have left the others waiting in a
  // collective call: end them all (a stop signal's 130/143 is every rank's, and ends cleanly).
  if (domain && domain->started() && status != 0 && status != 130 && status != 143) mpi.abort(status);
#endif
  return status;
}

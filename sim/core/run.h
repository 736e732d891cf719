#pragma once
// A whole run of a case: insert, settle (drum still, heat off), then tumble and heat, appending a
// frame to the log at the case's frame interval.
#include <string>

#include "core/domain_link.h"

namespace tumble {

struct Case; // case/case.h: only run_case and resume_run see it; the run below them holds RunParameters

struct RunOptions {
  std::string log_path;
  bool overwrite = false;
  double duration_s = -1; // < 0: the case's
  int threads = 0;        // 0: every CPU the machine has
  std::string command_line;
  bool quiet = false;     // no progress lines
  bool profile = false;   // after the run, each rank's wall time per phase of the step (core/step_profile.h)
  // A decomposed run (sim/parallel): this rank's link to the others; rank 0 writes the log and
  // the checkpoints, every rank steps its sub-domain. Null: the whole bed here.
  DomainLink* domain = nullptr;
};

// Returns the exit status: 0 finished, 130/143 interrupted by SIGINT/SIGTERM (log closed cleanly
// after the current frame, a checkpoint written). Bad input and escaped beads throw InputError.
int run_case(const Case& c, const RunOptions& options);

// Continues the run logged at options.log_path from its latest good checkpoint: the log is cut
// back to the frames at or before it and appended to. options.duration_s (>= 0) may extend it;
// options.threads 0 takes the checkpoint's thread count (any count reproduces the run bit for bit).
int resume_run(const RunOptions& options);

} // namespace tumble

#pragma once
// A run killed mid-way, as a crash kills it: the resume tests' common step.
#include <chrono>
#include <csignal>
#include <string>
#include <sys/wait.h>
#include <thread>

#include "log/checkpoint_file.h"

namespace tumble::test {

// Waits (at most a minute) until `log` has `count` checkpoints beside it, then kills `child` with
// SIGKILL and reaps it; its wait status.
inline int kill_once_checkpointed(pid_t child, const std::string& log, std::size_t count) {
  for (int i = 0; i < 60000 && list_checkpoints(log).size() < count; ++i) std::this_thread::sleep_for(std::chrono::milliseconds(1));
  kill(child, SIGKILL);
  int status = 0;
  waitpid(child, &status, 0);
  return status;
}

} // namespace tumble::test

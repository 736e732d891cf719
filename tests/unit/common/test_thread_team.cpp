// The core's thread team (common/thread_team.*): every chunk of a job runs exactly once, on any
// team size and chunk count; members take their own share first; a member held up in a chunk
// does not keep the others from finishing its share; solo running runs everything on the caller.
#include <catch2/catch.hpp>

#include <atomic>
#include <chrono>
#include <thread>
#include <vector>

#include "common/thread_team.h"

using namespace tumble;

TEST_CASE("thread team: every chunk once, whatever the team size and chunk count", "[unit][threads]") {
  for (int threads : {1, 2, 3, 5})
    for (std::size_t chunks : {std::size_t{0}, std::size_t{1}, std::size_t{2}, std::size_t{7}, std::size_t{16}, std::size_t{100}}) {
      ThreadTeam team(threads);
      for (int job = 0; job < 50; ++job) {
        std::vector<std::atomic<int>> runs(chunks);
        team.run_chunks(chunks, [&](std::size_t c) { runs[c].fetch_add(1); });
        for (std::size_t c = 0; c < chunks; ++c) REQUIRE(runs[c].load() == 1);
      }
    }
}

TEST_CASE("thread team: the caller's own share runs on the caller; a held-up member's share is taken by another",
          "[unit][threads]") {
  ThreadTeam team(2);
  const std::size_t chunks = 16;
  std::vector<std::thread::id> ran_on(chunks);
  std::atomic<int> rest_done{0};
  const std::thread::id caller = std::this_thread::get_id();
  // Whoever takes chunk 8 (the first of the helper's share) holds on to it until chunks 9-15, the
  // rest of that share, have run (30 s at most, so that a broken team fails rather than hangs):
  // taken by the helper, the caller must have taken them.
  team.run_chunks(chunks, [&](std::size_t c) {
    ran_on[c] = std::this_thread::get_id();
    if (c > 8) rest_done.fetch_add(1);
    if (c == 8 && ran_on[8] != caller)
      for (int i = 0; i < 30000 && rest_done.load() < 7; ++i) std::this_thread::sleep_for(std::chrono::milliseconds(1));
  });
  for (const auto& id : ran_on) REQUIRE(id != std::thread::id());
  CHECK(ran_on[0] == caller); // the caller starts with its own share
  CHECK(rest_done.load() == 7);
  if (ran_on[8] != caller)
    for (std::size_t c = 9; c < chunks; ++c) CHECK(ran_on[c] == caller);
}

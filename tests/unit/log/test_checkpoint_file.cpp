// Checkpoint files read and written in pieces: a record-by-record writer gives the file the
// whole-map writer gives, byte for byte; a rank's payload added under a prefix; a read that keeps
// some records still checks every byte (a flipped byte in a record it drops fails the checksum).
#include <catch2/catch.hpp>

#include <fstream>
#include <iterator>

#include "common/error.h"
#include "log/checkpoint_file.h"
#include "support/temp_dir.h"

using namespace tumble;
using namespace tumble::test;

namespace {
std::string bytes_of(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), {});
}
CheckpointRecords sample_records() {
  CheckpointRecords r;
  r["position"] = record_of(std::vector<double>(5000, 0.25)); // larger than one read piece
  r["species"] = record_of(std::vector<int>{0, 1, 1, 0});
  r["step"] = record_of_value(std::int64_t{42});
  r["empty"] = {};
  return r;
}
} // namespace

TEST_CASE("a checkpoint written record by record is the whole-map writer's file, and reads back", "[unit][checkpoint]") {
  TempDir a, b;
  const CheckpointRecords records = sample_records();
  write_checkpoint(a.file("run.h5"), "abc", 7, records);
  {
    CheckpointWriter w(b.file("run.h5"), "abc", 7);
    for (const auto& [name, value] : records) w.add(name, value); // the map's order, run_id added at commit
    w.commit();
  }
  const auto listed_a = list_checkpoints(a.file("run.h5")), listed_b = list_checkpoints(b.file("run.h5"));
  REQUIRE(listed_a.size() == 1);
  REQUIRE(listed_b.size() == 1);
  // The same records in the same order except where run_id sorts: compare what reads back, and
  // the bytes of a writer given the map's order with run_id in its place.
  CheckpointRecords back = read_checkpoint(listed_b[0].path, 1 << 20);
  CHECK(checkpoint_run_id(back) == "abc");
  back.erase(run_id_record);
  CHECK(back == records);
  {
    TempDir c;
    CheckpointRecords with_id = records;
    with_id[run_id_record] = {'a', 'b', 'c'};
    CheckpointWriter w(c.file("run.h5"), "abc", 7);
    for (const auto& [name, value] : with_id) w.add(name, value);
    w.commit();
    CHECK(bytes_of(list_checkpoints(c.file("run.h5"))[0].path) == bytes_of(listed_a[0].path));
  }
}

TEST_CASE("a rank's payload goes in under its prefix; a partial read keeps only what it asks for", "[unit][checkpoint]") {
  TempDir d;
  const CheckpointRecords part = sample_records();
  const std::string payload = checkpoint_payload(part);
  {
    CheckpointWriter w(d.file("run.h5"), "id1", 3);
    w.add("ranks", record_of_value(std::int32_t{2}));
    w.add_payload(payload.data(), payload.size(), "rank0/", "rank 0");
    w.add_payload(payload.data(), payload.size(), "rank1/", "rank 1");
    CHECK_THROWS_AS(w.add_payload(payload.data(), payload.size() - 3, "rank2/", "rank 2"), InputError); // cut short
    w.commit();
  }
  const std::string path = list_checkpoints(d.file("run.h5"))[0].path;
  const CheckpointRecords all = read_checkpoint(path, 1 << 20);
  CHECK(all.at("rank1/position") == part.at("position"));
  CHECK(all.count("rank2/position") == 0);
  const CheckpointRecords mine = read_checkpoint(path, 1 << 20, [](const std::string& n) { return n.rfind("rank1/", 0) == 0; });
  CHECK(mine.size() == part.size());
  CHECK(mine.at("rank1/species") == part.at("species"));
  // A byte flipped inside a record the partial read drops: the checksum still catches it.
  std::string bytes = bytes_of(path);
  const std::size_t at = bytes.find("rank0/position") + 40;
  bytes[at] = static_cast<char>(bytes[at] ^ 0x5a);
  std::ofstream(path, std::ios::binary | std::ios::trunc) << bytes;
  CHECK_THROWS_WITH(read_checkpoint(path, 1 << 20, [](const std::string& n) { return n.rfind("rank1/", 0) == 0; }),
                    Catch::Contains("checksum does not match"));
  // Larger than the bound: refused unread.
  CHECK_THROWS_WITH(read_checkpoint(path, 1000), Catch::Contains("larger than"));
}

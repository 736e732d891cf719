// Frame chunks encoded away from the writer (log/frame_chunks.h): a log whose frames were stored
// as chunks a ChunkEncoder made holds, chunk for chunk, the bytes of a log a lone writer appended
// the same values to, in both storage modes, with an edge slab, and reads the same. A log's
// stored chunks copied as they are (a resume's cut) make the same log; a damaged one is refused.
#include <catch2/catch.hpp>

#include <hdf5.h>

#include <cstdio>
#include <string>
#include <vector>

#include "common/error.h"
#include "log/frame_chunks.h"
#include "log/log_copy.h"
#include "log/log_reader.h"
#include "log/log_writer.h"
#include "support/synthetic_log.h"
#include "support/temp_dir.h"

using namespace tumble;
using namespace tumble::test;

namespace {

// Every chunk of a dataset: its filter mask and stored bytes, in offset order.
std::vector<std::pair<std::uint32_t, std::string>> chunks_of(hid_t file, const std::string& path) {
  const hid_t d = H5Dopen2(file, path.c_str(), H5P_DEFAULT);
  REQUIRE(d >= 0);
  const hid_t space = H5Dget_space(d), dcpl = H5Dget_create_plist(d);
  const int rank = H5Sget_simple_extent_ndims(space);
  std::vector<hsize_t> dims(rank), chunk(rank), at(rank, 0);
  H5Sget_simple_extent_dims(space, dims.data(), nullptr);
  REQUIRE(H5Pget_chunk(dcpl, rank, chunk.data()) == rank);
  std::vector<std::pair<std::uint32_t, std::string>> out;
  for (bool more = dims[0] > 0; more;) {
    hsize_t size = 0;
    REQUIRE(H5Dget_chunk_storage_size(d, at.data(), &size) >= 0);
    std::pair<std::uint32_t, std::string> c{0, std::string(size, '\0')};
    REQUIRE(H5Dread_chunk(d, H5P_DEFAULT, at.data(), &c.first, c.second.data()) >= 0);
    out.push_back(std::move(c));
    more = false;
    for (int k = rank - 1; k >= 0 && !more; --k) {
      at[k] += chunk[k];
      if (at[k] < dims[k]) more = true;
      else at[k] = 0;
    }
  }
  H5Pclose(dcpl), H5Sclose(space), H5Dclose(d);
  return out;
}

// The frame's values of dataset `d` of the run group (position, then the header's series).
const void* values_of(const OwnedFrame& f, std::size_t d) { return d == 0 ? static_cast<const void*>(f.position.data()) : f.view.bead_values[d - 1]; }

// Writes the same frames both ways: `lone` by append, `chunked` through a ChunkEncoder made from
// the layout's bytes, slab by slab.
void write_both(const std::string& lone, const std::string& chunked, const LogHeader& h, std::size_t n, bool velocities) {
  LogWriter a = LogWriter::create(lone, h, false), b = LogWriter::create(chunked, h, false);
  const FrameChunkLayout layout = FrameChunkLayout::from_bytes(b.chunk_layout().to_bytes());
  REQUIRE(layout.beads == n);
  ChunkEncoder encoder(layout);
  auto store = [&](LogGroup g, const OwnedFrame& f) {
    b.begin_frame(g);
    const auto& datasets = layout.group(g);
    for (std::size_t d = 0; d < datasets.size(); ++d) {
      const std::size_t bytes = bead_width(datasets[d]) * (datasets[d].counts ? 4 : 8);
      for (std::size_t s = 0; s < layout.slabs(); ++s)
        for (std::size_t part = 0; part < chunks_per_slab(datasets[d]); ++part) {
          const auto* v = static_cast<const unsigned char*>(values_of(f, d)) + s * layout.slab_beads * bytes;
          b.write_chunk(g, d, s, part, encoder.encode(g, d, part, v, layout.beads_in(s)));
        }
    }
    b.end_frame(g, f.view);
  };
  const OwnedFrame settled = synthetic_frame(n, 9, velocities);
  a.append(LogGroup::settling, settled.view);
  store(LogGroup::settling, settled);
  for (std::size_t k = 0; k < 2; ++k) {
    const OwnedFrame f = synthetic_frame(n, k + 1, velocities);
    a.append(LogGroup::run, f.view);
    store(LogGroup::run, f);
  }
  a.close(true), b.close(true);
}

void require_same_chunks(const std::string& lone, const std::string& chunked, const LogHeader& h) {
  const hid_t fa = H5Fopen(lone.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT), fb = H5Fopen(chunked.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  REQUIRE(fa >= 0);
  REQUIRE(fb >= 0);
  std::vector<std::string> paths{"/particles/beads/position/value", "/particles/settling/position/value"};
  for (const BeadSeries& s : h.bead_series) paths.push_back("/particles/beads/" + s.name + "/value");
  for (const std::string& p : paths) {
    INFO(p);
    const auto ca = chunks_of(fa, p), cb = chunks_of(fb, p);
    REQUIRE(ca.size() == cb.size());
    REQUIRE(!ca.empty());
    for (std::size_t c = 0; c < ca.size(); ++c) {
      INFO("chunk " << c);
      CHECK(ca[c].first == cb[c].first);
      CHECK(ca[c].second == cb[c].second);
    }
  }
  H5Fclose(fa), H5Fclose(fb);
}

// The two logs (of write_both's two run frames and one settling frame) read the same: steps,
// mean temperature, every value series and the counts of frame 1, the positions of both groups.
void require_same_values(const LogReader& a, const LogReader& b, const LogHeader& h) {
  REQUIRE(b.frame_count() == 2);
  REQUIRE(b.frame_count(LogGroup::settling) == 1);
  CHECK(a.steps() == b.steps());
  CHECK(a.mean_temperature() == b.mean_temperature());
  std::vector<float> xa, xb;
  for (std::size_t s = 0; s < h.bead_series.size(); ++s) {
    if (h.bead_series[s].counts) continue;
    INFO(h.bead_series[s].name);
    a.read_series(s, 1, xa), b.read_series(s, 1, xb);
    CHECK(xa == xb);
  }
  a.read_position(1, xa), b.read_position(1, xb);
  CHECK(xa == xb);
  a.read_position(0, xa, LogGroup::settling), b.read_position(0, xb, LogGroup::settling);
  CHECK(xa == xb);
  std::vector<std::uint32_t> ea, eb;
  a.read_wall_contact_episodes(1, ea), b.read_wall_contact_episodes(1, eb);
  CHECK(ea == eb);
}

} // namespace

TEST_CASE("chunks encoded away from the writer are the lone writer's, byte for byte", "[log][frame-chunks]") {
  TempDir dir;
  // 300 001 beads: a full slab of 2^18 and an edge slab of 37 857; 1 000: one slab, the bed.
  for (const std::size_t n : {std::size_t{1000}, std::size_t{300001}}) {
    for (const LogStorage storage : {LogStorage::lossless, LogStorage::quantized}) {
      const bool velocities = n == 1000;
      LogHeader h = synthetic_header(n, storage);
      h.write_velocities = velocities;
      set_standard_series(h);
      const std::string tag = std::to_string(n) + (storage == LogStorage::quantized ? "q" : "l");
      INFO(tag);
      const std::string lone = dir.file("lone" + tag + ".h5"), chunked = dir.file("chunked" + tag + ".h5");
      write_both(lone, chunked, h, n, velocities);
      require_same_chunks(lone, chunked, h);
      require_same_values(LogReader(lone), LogReader(chunked), h);
    }
  }
}

TEST_CASE("a frame chunk layout's bytes are checked when read", "[log][frame-chunks]") {
  TempDir dir;
  LogWriter w = LogWriter::create(dir.file("l.h5"), synthetic_header(10), false);
  const std::string bytes = w.chunk_layout().to_bytes();
  const FrameChunkLayout back = FrameChunkLayout::from_bytes(bytes);
  CHECK(back.beads == 10);
  CHECK(back.slab_beads == 10);
  REQUIRE(back.run.size() == 1 + synthetic_header(10).bead_series.size());
  CHECK(back.run[0].name == "position");
  CHECK(chunks_per_slab(back.run[0]) == 3);
  CHECK(bead_width(back.run.back()) == 1);
  CHECK_THROWS(FrameChunkLayout::from_bytes(bytes.substr(0, bytes.size() - 1)));
  CHECK_THROWS(FrameChunkLayout::from_bytes(bytes + "x"));
  CHECK_THROWS(FrameChunkLayout::from_bytes("not a layout"));
  // A chunk outside the dataset is refused, not written.
  ChunkEncoder e(back);
  const std::vector<double> t(10, 300.0);
  const EncodedChunk c = e.encode(LogGroup::run, 1, 0, t.data(), 10);
  w.begin_frame(LogGroup::run);
  CHECK_THROWS(w.write_chunk(LogGroup::run, 1, 1, 0, c));
  CHECK_THROWS(w.write_chunk(LogGroup::run, 99, 0, 0, c));
  CHECK_THROWS(e.encode(LogGroup::run, 0, 3, t.data(), 10));
}

// A log's frames copied into a log made with its header (log/log_copy.h, a resume's cut): as
// stored, chunk for chunk the same log; decoded, the same values.
TEST_CASE("a log's chunks copied as stored make the same log, and a damaged chunk is refused", "[log][frame-chunks]") {
  TempDir dir;
  for (const LogStorage storage : {LogStorage::lossless, LogStorage::quantized}) {
    const std::size_t n = 1000;
    LogHeader h = synthetic_header(n, storage);
    h.write_velocities = true;
    set_standard_series(h);
    const std::string tag = storage == LogStorage::quantized ? "q" : "l";
    INFO(tag);
    const std::string from = dir.file("from" + tag + ".h5"), unused = dir.file("unused" + tag + ".h5");
    write_both(from, unused, h, n, true);
    for (const FrameCopy how : {FrameCopy::as_stored, FrameCopy::decoded}) {
      const std::string to = dir.file("to" + tag + (how == FrameCopy::as_stored ? "s" : "d") + ".h5");
      {
        LogReader old(from);
        REQUIRE(old.frame_count() == 2);
        LogWriter w = LogWriter::create(to, old.header(), false);
        CHECK(copy_frames(old, w, 2, how) == (how == FrameCopy::as_stored));
        CHECK_THROWS_AS(old.read_chunk(LogGroup::run, 0, old.frame_count(), 0, 0), InputError); // no such frame
        w.close(true);
      }
      if (how == FrameCopy::as_stored) require_same_chunks(from, to, h);
      require_same_values(LogReader(from), LogReader(to), h);
    }
    // Another layout (the other storage mode) is not the same encoding: copied decoded.
    LogHeader other = h;
    other.storage = storage == LogStorage::quantized ? LogStorage::lossless : LogStorage::quantized;
    LogWriter w2 = LogWriter::create(dir.file("other" + tag + ".h5"), other, false);
    LogReader old(from);
    CHECK_FALSE(same_encoding(old.chunk_layout(), w2.chunk_layout()));
    CHECK_FALSE(copy_frames(old, w2, 2));
    CHECK(w2.frame_count(LogGroup::run) == 2);
  }

  // One byte of a stored chunk flipped in the file: its checksum fails, with the frame named.
  const std::string log = dir.file("froml.h5");
  haddr_t at = 0;
  {
    const hid_t f = H5Fopen(log.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
    const hid_t d = H5Dopen2(f, "/particles/beads/temperature/value", H5P_DEFAULT);
    const hsize_t offset[2] = {1, 0};
    unsigned mask = 0;
    hsize_t size = 0;
    REQUIRE(H5Dget_chunk_info_by_coord(d, offset, &mask, &at, &size) >= 0);
    REQUIRE(size > 16);
    H5Dclose(d), H5Fclose(f);
  }
  const std::size_t temperature = 1 + static_cast<std::size_t>(LogReader(log).header().series_index("temperature"));
  REQUIRE_NOTHROW(LogReader(log).read_chunk(LogGroup::run, temperature, 1, 0, 0));
  {
    std::FILE* f = std::fopen(log.c_str(), "r+b");
    REQUIRE(f);
    std::fseek(f, static_cast<long>(at + 8), SEEK_SET);
    const int c = std::fgetc(f);
    std::fseek(f, static_cast<long>(at + 8), SEEK_SET);
    std::fputc(c ^ 0x10, f);
    std::fclose(f);
  }
  const LogReader damaged(log);
  CHECK_THROWS_WITH(damaged.read_chunk(LogGroup::run, temperature, 1, 0, 0), Catch::Contains("of frame 1") && Catch::Contains("checksum"));
  CHECK_NOTHROW(damaged.read_chunk(LogGroup::run, temperature, 0, 0, 0)); // the other frames' are whole
}

TEST_CASE("HDF5's Fletcher-32: the sums of big-endian 16-bit words, an odd last byte high", "[log][frame-chunks]") {
  // By hand: "abcd" is the words 0x6162, 0x6364: sum1 = 0xc4c6, sum2 = 0x6162 + 0xc4c6 = 0x12628 -> 0x2629.
  const unsigned char abcd[] = {'a', 'b', 'c', 'd'};
  CHECK(fletcher32(abcd, 4) == 0x2629c4c6u);
  // "abcde": then 0x6500, sum1 = 0x129c6, sum2 = 0x2629 + 0x129c6 = 0x14fef, folded 0x29c7 and 0x4ff0.
  const unsigned char abcde[] = {'a', 'b', 'c', 'd', 'e'};
  CHECK(fletcher32(abcde, 5) == 0x4ff029c7u);
  // Appended little-endian, the chunk matches; one bit off, it does not.
  std::string chunk = "abcd";
  for (int b = 0; b < 4; ++b) chunk.push_back(static_cast<char>((0x2629c4c6u >> (8 * b)) & 0xff));
  CHECK(fletcher32_matches(chunk));
  chunk[1] ^= 1;
  CHECK_FALSE(fletcher32_matches(chunk));
  CHECK_FALSE(fletcher32_matches("abc"));
}

#pragma once
// A log's frame chunks made away from the process that writes the file. A decomposed run never
// gathers a frame: each rank takes the beads of its bead-id slabs (a slab is one chunk's beads:
// 2^18, or the whole bed when it is smaller), runs the log's own filter pipeline on their chunks
// here (ChunkEncoder), and rank 0 stores the encoded chunks as they are (LogWriter::write_chunk,
// HDF5's direct chunk write). The file is byte for byte the one a lone writer makes of the same
// values (tests/unit/log/test_frame_chunks.cpp).
//
// Why not parallel HDF5 (MPI-IO, each rank writing its slab collectively): its file driver has no
// SWMR, the mode that keeps a log readable after a kill (log_writer.h), and it has no direct chunk
// writes; a collective filtered write would also make every rank open the file and take part in
// every metadata change of the log.
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "log/log_types.h"

namespace tumble {

// The per-bead frame datasets of a log as its file holds them: what it takes to make the same
// chunks elsewhere. It travels to every rank as bytes.
struct FrameChunkLayout {
  struct Dataset {
    std::string name;                  // the series' (position for the positions)
    std::string type;                  // the file type, H5Tencode'd
    std::string creation;              // the creation property list (chunk, filters), H5Pencode'd
    std::vector<std::uint64_t> inner;  // the dimensions after the frame axis: {N}, {N, 3}, {N, walls}
    std::vector<std::uint64_t> chunk;  // the chunk's, after the frame axis
    bool counts = false;               // uint32 counts in memory, else doubles
  };
  std::uint64_t beads = 0;      // N
  std::uint64_t slab_beads = 0; // beads per chunk: the slab
  // run: position, then each per-bead series in LogWriter::bead_series() order; settling: position.
  std::vector<Dataset> run, settling;

  const std::vector<Dataset>& group(LogGroup g) const { return g == LogGroup::run ? run : settling; }
  std::size_t slabs() const { return slab_beads ? static_cast<std::size_t>((beads + slab_beads - 1) / slab_beads) : 0; }
  std::size_t beads_in(std::size_t slab) const;
  std::string to_bytes() const;
  // Refuses (std::runtime_error) bytes that are not a layout to_bytes() made.
  static FrameChunkLayout from_bytes(const std::string& bytes);
};

// Values a bead has in a dataset (1, 3 or the walls), and the chunks a slab has of it (a vector
// series is chunked per component: 3; otherwise 1).
std::size_t bead_width(const FrameChunkLayout::Dataset& d);
std::size_t chunks_per_slab(const FrameChunkLayout::Dataset& d);

struct EncodedChunk {
  std::uint32_t filter_mask = 0; // the filters skipped (HDF5's mask): 0, all applied
  std::string bytes;             // as the file stores them
};

// A per-bead frame dataset (its hid_t) as a layout describes it; `inner` its dimensions after the
// frame axis. std::runtime_error if it is not chunked by frame.
FrameChunkLayout::Dataset describe_frame_dataset(const std::string& name, std::int64_t dataset,
                                                 const std::vector<std::uint64_t>& inner);
// The beads of a slab: the run position's chunk's, when every dataset's chunk holds as many (else
// 0: not a layout this tumble writes).
std::uint64_t common_slab_beads(const FrameChunkLayout& layout);
// Whether a chunk stored under one layout is, as it is, a chunk of the other: the same beads and
// slab, and each dataset's name, type, shape, chunk and filters the same (a log cut back on
// resume copies its chunks only then: tumble-sim --resume).
bool same_encoding(const FrameChunkLayout& a, const FrameChunkLayout& b);

// HDF5's Fletcher-32 checksum of a filtered chunk (the last filter of every per-bead dataset,
// log_writer.cpp): Fletcher (1982), "An arithmetic checksum for serial transmissions", IEEE Trans.
// Commun. 30(1), over big-endian 16-bit words, an odd last byte as the high byte of a word, both
// sums folded to 16 bits (HDF5's H5_checksum_fletcher32). The filter appends it to the chunk
// little-endian; its reader also takes the value with the bytes of each 16-bit half swapped (files
// of HDF5 1.6.2 and earlier). `bytes` is the whole stored chunk, checksum included.
std::uint32_t fletcher32(const unsigned char* data, std::size_t size);
bool fletcher32_matches(const std::string& bytes);

// Runs a layout's filters on chunks, in a file of its own kept in memory (HDF5's core driver).
class ChunkEncoder {
public:
  explicit ChunkEncoder(const FrameChunkLayout& layout);
  ChunkEncoder(ChunkEncoder&&) noexcept;
  ChunkEncoder& operator=(ChunkEncoder&&) noexcept;
  ~ChunkEncoder();
  // Chunk `part` of dataset `d` of group `g` for `count` beads (a slab's): `values` holds
  // count x bead_width values, doubles or uint32 counts, as LogWriter::append takes them.
  EncodedChunk encode(LogGroup g, std::size_t d, std::size_t part, const void* values, std::size_t count);

private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

} // namespace tumble

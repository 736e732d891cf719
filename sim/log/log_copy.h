#pragma once
// A log's frames copied into another log made with its header: what a resume does when it cuts a
// log back to its checkpoint (core/resume.cpp), since HDF5 cannot shrink a file.
#include <cstddef>

#include "log/log_reader.h"
#include "log/log_writer.h"

namespace tumble {

enum class FrameCopy {
  as_stored,  // each per-bead chunk as the old log stores it, when the two logs lay them out the
              // same way (same_encoding: always, for a log of this tumble-sim), else decoded
  decoded,    // every value read and written again (the filters run twice)
};

// Every settling frame and the first `run_frames` run frames of `from`, with their observables
// (the run's and each heat variant's), appended to `to`. Copied as stored, nothing is decoded or
// encoded again and each chunk is checked (its size and checksum, LogReader::read_chunk); decoded,
// each value is checked as every reader checks it. Returns whether the chunks were copied as
// stored. `from`'s selected heat variant is the run's own afterwards.
bool copy_frames(LogReader& from, LogWriter& to, std::size_t run_frames, FrameCopy how = FrameCopy::as_stored);

} // namespace tumble

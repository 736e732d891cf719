#pragma once
// Appends frames to a tumble log (HDF5, H5MD layout; see log_schema.h). Crash-safe: the file is
// written in HDF5's SWMR mode and flushed after every frame, so a writer killed at any moment
// leaves a log that opens and holds every frame flushed before the kill, and a reader may open
// it while it is written.
#include <memory>
#include <string>

#include "common/safe_files.h"
#include "log/frame_chunks.h"
#include "log/log_types.h"

namespace tumble {

class LogWriter {
public:
  // Creates a new log at `path`: made whole under a name of its own (exclusively), locked, then
  // renamed to `path`. Refuses an existing file unless `overwrite`, and a log another process is
  // writing always.
  static LogWriter create(const std::string& path, const LogHeader& header, bool overwrite);
  // The same, left under its temporary name until publish(replace) renames it to `path` (a log
  // cut back on resume is written whole first); destroyed unpublished, it is removed.
  static LogWriter create_unpublished(const std::string& path, const LogHeader& header);
  void publish(bool replace);
  // Reopens a log that was closed cleanly, to append more frames (locked while it is written).
  static LogWriter reopen(const std::string& path);

  LogWriter(LogWriter&&) noexcept;
  LogWriter& operator=(LogWriter&&) noexcept;
  ~LogWriter(); // closes (without marking the run finished)

  void append(LogGroup group, const FrameView& frame);
  // The same frame in three calls, its per-bead values as chunks encoded elsewhere
  // (log/frame_chunks.h; a decomposed run's ranks): begin_frame extends the group's per-bead
  // datasets by a frame; write_chunk stores chunk `part` of slab `slab` of dataset `d` of the
  // layout's group, as it is; end_frame writes the frame's step, time and observables (FrameView's
  // per-bead pointers unused) and flushes. Until end_frame the frame is not in the log.
  FrameChunkLayout chunk_layout() const;
  void begin_frame(LogGroup group);
  void write_chunk(LogGroup group, std::size_t d, std::size_t slab, std::size_t part, const EncodedChunk& chunk);
  void end_frame(LogGroup group, const FrameView& frame);
  std::size_t frame_count(LogGroup group) const;
  const std::string& path() const;
  const std::string& run_id() const; // the header's run_id, which its checkpoints carry
  // The per-bead series of the run frames, in the order append() takes them (FrameView::
  // bead_values): the header's, or for a reopened log the file's.
  const std::vector<BeadSeries>& bead_series() const;

  // Closes the file; `finished` records that the run reached its end; the XDMF file beside the
  // log is rewritten unless `xdmf` is false.
  void close(bool finished, bool xdmf = true);

private:
  void append_frame(LogGroup group, const FrameView& frame);
  void finish_frame(LogGroup group, const FrameView& frame);
  struct Impl;
  explicit LogWriter(std::unique_ptr<Impl> impl);
  std::unique_ptr<Impl> impl_;
};

// Writes PATH.xmf beside a log: the run's frames as a time series of points with their fields,
// which ParaView opens with no converter.
// An existing .xmf is replaced only when `replace`.
void write_xdmf(const std::string& log_path, bool replace);
// The sidecar's name: the log's with its extension replaced by .xmf.
inline std::string xdmf_path_of(const std::string& log_path) {
  std::string p = log_path;
  const auto slash = p.find_last_of('/'), dot = p.find_last_of('.');
  if (dot != std::string::npos && (slash == std::string::npos || dot > slash)) p.erase(dot);
  return p + ".xmf";
}

} // namespace tumble

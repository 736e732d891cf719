#pragma once
// The run report: one self-contained HTML page (every figure, image and movie embedded as data,
// so the page can be mailed or opened on a laptop alone) for one analysis of one or more logs,
// with the indices' CSV beside it:
//   DIR/report.html   the runs' key values (from each log's case), the last frame's indices, the
//                     paper's figures, a field map of each log, the images and movie given
//   DIR/indices.csv   the full table (tumble-analyze's CSV)
#include <string>
#include <vector>

#include "pipeline/analyze_logs.h"

namespace tumble {

struct ReportInputs {
  std::vector<std::string> images; // PNG files to show (e.g. tumble-render's), in order
  std::string movie;               // a GIF or MP4 to show, or empty
};

// The files the report writes into `dir` (for checking them before the work).
std::vector<std::string> report_paths(const std::string& dir);
// Refuses (one line starting with `what` and the path) a file the report cannot show: not a
// regular file, not .png, .gif or .mp4, or not what its name says (its first bytes).
void check_report_media(const std::string& path, const std::string& what);
// Writes the report; every embedded file is read whole, and a missing one is an InputError
// naming it. Returns the page's path.
std::string write_report(const std::string& dir, const std::vector<LogAnalysis>& results, const AnalysisOptions& options,
                         const ReportInputs& inputs);

} // namespace tumble

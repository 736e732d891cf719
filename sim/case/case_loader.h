#pragma once
#include <string>
#include <vector>

#include "case/case.h"

namespace tumble {

// Parses and validates a TOML case file, with `--set KEY=VALUE` overrides applied first and
// `--variant NAME:KEY=VALUE[,...]` heat variants (case/heat_variants.h) added to its own. Any
// problem throws InputError naming the file, the key and the reason; nothing is half-loaded.
Case load_case_file(const std::string& path, const std::vector<std::string>& overrides = {},
                    const std::vector<std::string>& variant_options = {});

// Same from text in memory (a log's stored case); `origin` names it in error messages.
Case load_case_text(const std::string& text, const std::string& origin, const std::vector<std::string>& overrides = {},
                    const std::vector<std::string>& variant_options = {});

// A bound on the memory a run of this case takes per bead (bytes), for the up-front check.
double estimated_bytes_per_bead(const Case& c);

// The resolved case as "key = value" lines (arrays of tables indexed), for the log.
std::vector<std::string> flatten_case_values(const Case& c);

} // namespace tumble

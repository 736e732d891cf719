#pragma once
#include <string>

namespace tumble::test {
inline std::string source_path(const std::string& rel) { return std::string(TUMBLE_SOURCE_DIR) + "/" + rel; }
inline std::string bin_path(const std::string& name) { return std::string(TUMBLE_BIN_DIR) + "/" + name; }
} // namespace tumble::test

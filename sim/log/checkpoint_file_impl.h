#pragma once
#include <cstring>
#include <stdexcept>

#include "common/error.h"

namespace tumble {
template <class T> std::vector<T> record_as(const CheckpointRecords& r, const std::string& name, const std::string& path) {
  const auto it = r.find(name);
  if (it == r.end()) throw InputError(path + ": checkpoint has no record '" + name + "'");
  if (it->second.size() % sizeof(T) != 0) throw InputError(path + ": checkpoint record '" + name + "' has a bad size");
  std::vector<T> out(it->second.size() / sizeof(T));
  if (!out.empty()) std::memcpy(static_cast<void*>(out.data()), it->second.data(), it->second.size()); // plain data (doubles, ints)
  return out;
}
} // namespace tumble

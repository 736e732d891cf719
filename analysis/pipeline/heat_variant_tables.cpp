#include "pipeline/heat_variant_tables.h"

#include "common/error.h"

namespace tumble {

LogReader open_for_heat(const std::string& path, const std::string& channel) {
  LogReader log(path);
  if (!channel.empty()) log.select_heat_variant(channel);
  return log;
}

std::vector<std::string> heat_channels_of(const std::vector<std::string>& logs, const std::string& option) {
  if (option != "all") return {option};
  std::vector<std::string> channels{""}, first;
  for (std::size_t k = 0; k < logs.size(); ++k) {
    const LogReader log(logs[k]);
    std::vector<std::string> names;
    for (const HeatVariantInfo& v : log.header().heat_variants) names.push_back(v.name);
    if (k == 0) first = names;
    else if (names != first)
      throw InputError("--heat-variant all: " + logs[k] + " has other heat variants than " + logs[0] + "; analyse them apart");
  }
  if (first.empty()) throw InputError("--heat-variant all: " + logs.front() + " has no heat variants");
  channels.insert(channels.end(), first.begin(), first.end());
  return channels;
}

} // namespace tumble

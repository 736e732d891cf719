// libFuzzer target: the case loader over mutated case files (seeds: cases/*.toml), each also
// with a few --set overrides. Every bad input must end in an InputError (one clear line); any
// other exception, a crash, a hang or a sanitizer report is a bug.
#include <cstdint>
#include <string>
#include <vector>

#include "case/case_loader.h"
#include "case/case_report.h"
#include "common/error.h"

#include <sstream>

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  // The last line, when it reads "#set KEY=VALUE", is taken as an override as well.
  std::vector<std::string> overrides;
  if (const auto at = text.rfind("\n#set "); at != std::string::npos) overrides.push_back(text.substr(at + 6));
  try {
    const tumble::Case c = tumble::load_case_text(text, "fuzz.toml", overrides);
    std::ostringstream report;
    tumble::print_case_report(report, c);
    (void)tumble::flatten_case_values(c);
  } catch (const tumble::InputError&) {
  }
  return 0;
}

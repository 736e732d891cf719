#pragma once
// The shape of TOML text, checked before it is parsed (a 50 000-segment table header ran the
// parser's recursion off the stack): at most 32 levels of nested arrays and inline tables, keys
// of at most 32 dotted parts and 1 024 characters, no control characters (NUL included). Throws
// InputError naming `origin` and the line.
#include <string>

namespace tumble {
void check_toml_shape(const std::string& text, const std::string& origin);
} // namespace tumble

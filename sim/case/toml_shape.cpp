// The shape of a case's TOML, checked before toml++ parses it (case/toml_shape.h).
#include "case/toml_shape.h"

#include <string>

#include "common/error.h"

namespace tumble {
namespace {

// The most a case's TOML may nest (arrays and inline tables inside one another), the most
// segments one dotted key or table header may have, and the longest key: a case needs 4, 4 and
// 40; past these the parser's recursion would run off the stack (a 50 000-segment header did).
constexpr int max_toml_depth = 32;
constexpr int max_key_segments = 32;
constexpr std::size_t max_key_length = 1024;

// Checks the shape of TOML text before it is parsed: nesting, dotted keys and key lengths, and
// no control characters (NUL included) outside comments and multi-line strings' line breaks.
// A small scanner of TOML's lexical rules (strings, comments, headers, keys, inline tables); what
// it lets through, the parser judges. Errors name `origin`, the line and the limit.
class TomlShapeScanner {
public:
  TomlShapeScanner(const std::string& text, const std::string& origin) : text_(text), origin_(origin) {}

  void scan() {
    for (std::size_t i = 0; i < text_.size(); ++i) {
      const char c = text_[i];
      if (c == '\n') {
        new_line();
        continue;
      }
      check_printable(c, "in the case file");
      if (c == ' ' || c == '\t' || c == '\r') continue;
      if (c == '#') {
        while (i + 1 < text_.size() && text_[i + 1] != '\n') ++i;
        continue;
      }
      if (c == '"' || c == '\'') {
        i = skip_string(i);
        line_start_ = false;
        continue;
      }
      i = structure(i);
    }
  }

private:
  [[noreturn]] void fail(const std::string& reason) const {
    throw InputError(origin_ + ":" + std::to_string(line_) + ": " + reason);
  }
  void check_printable(char c, const char* where) const {
    const auto u = static_cast<unsigned char>(c);
    if ((u < 0x20 && c != '\t' && c != '\r' && c != '\n') || u == 0x7f)
      fail("a control character (code " + std::to_string(u) + ") " + where);
  }
  void key_char() {
    if (++key_length_ > max_key_length) fail("a key longer than " + std::to_string(max_key_length) + " characters");
  }
  void start_key() { in_key_ = true, segments_ = 1, key_length_ = 0; }
  void new_line() {
    ++line_;
    if (stack_.empty()) start_key(), line_start_ = true, in_header_ = false;
  }

  // A basic or literal string, single- or multi-line, from its opening quote at `i`: the index
  // of its last character. Its characters count toward a key's length when it is one.
  std::size_t skip_string(std::size_t i) {
    const char q = text_[i];
    const std::size_t n = text_.size();
    const bool multi = i + 2 < n && text_[i + 1] == q && text_[i + 2] == q;
    for (std::size_t j = i + (multi ? 3 : 1);; ++j) {
      if (j >= n) fail("a string that never ends");
      const char d = text_[j];
      if (d == '\n') {
        if (!multi) fail("a line break inside a string");
        ++line_;
        continue;
      }
      check_printable(d, "in a string");
      if (in_key_) key_char();
      if (q == '"' && d == '\\') {
        ++j;
        continue;
      }
      if (d == q && (!multi || (j + 2 < n && text_[j + 1] == q && text_[j + 2] == q))) return j + (multi ? 2 : 0);
    }
  }

  // Everything outside strings and comments: headers, dotted keys, '=', brackets and braces.
  // Returns the index of the last character taken.
  std::size_t structure(std::size_t i) {
    const char c = text_[i];
    const bool second = i + 1 < text_.size() && text_[i + 1] == c; // [[ or ]]
    if (line_start_ && stack_.empty() && c == '[') {
      in_header_ = true, line_start_ = false;
      return second ? i + 1 : i;
    }
    line_start_ = false;
    if (in_header_ && c == ']') {
      in_header_ = false, in_key_ = false;
      return second ? i + 1 : i;
    }
    if (in_key_) {
      key(c);
      return i;
    }
    if (c == '[' || c == '{') {
      if (static_cast<int>(stack_.size()) >= max_toml_depth)
        fail("arrays or tables nested more than " + std::to_string(max_toml_depth) + " deep");
      stack_.push_back(c);
      if (c == '{') start_key();
    } else if ((c == ']' || c == '}') && !stack_.empty()) {
      stack_.pop_back();
    } else if (c == ',' && !stack_.empty() && stack_.back() == '{') {
      start_key();
    }
    return i;
  }

  // One character of a key: a dot starts a segment, '=' ends the key, '}' an empty inline table.
  void key(char c) {
    if (c == '.') {
      if (++segments_ > max_key_segments) fail("a key of more than " + std::to_string(max_key_segments) + " dotted parts");
    } else if (c == '=') {
      in_key_ = false, segments_ = 1, key_length_ = 0;
    } else if (c == '}' && !stack_.empty() && stack_.back() == '{') {
      stack_.pop_back(), in_key_ = false;
    } else {
      key_char();
    }
  }

  const std::string& text_;
  const std::string& origin_;
  int line_ = 1, segments_ = 1;
  std::size_t key_length_ = 0;
  std::string stack_;      // '[' (array) and '{' (inline table) now open
  bool in_key_ = true;     // at a key (a line's start, or after '{' or ',' in an inline table)
  bool in_header_ = false; // inside [table] or [[table]]
  bool line_start_ = true;
};


} // namespace

void check_toml_shape(const std::string& text, const std::string& origin) { TomlShapeScanner(text, origin).scan(); }

} // namespace tumble

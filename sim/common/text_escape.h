#pragma once
// Text made safe where it goes: a CSV field, XML or HTML markup.
//
// csv_field: one CSV field (RFC 4180): quoted, its quotes doubled, when it holds a comma, a
// quote, a line break or leading or trailing space; as it is otherwise. Column names made from
// population and species names, and log paths, go through it.
#include <string>

namespace tumble {

inline std::string csv_field(const std::string& text) {
  const bool quote = text.find_first_of(",\"\r\n") != std::string::npos ||
                     (!text.empty() && (text.front() == ' ' || text.back() == ' '));
  if (!quote) return text;
  std::string out = "\"";
  for (char c : text) {
    if (c == '"') out += '"';
    out += c;
  }
  return out + "\"";
}

// A line for the terminal: every control character (a newline, ESC, DEL, …) that a name or path
// the line quotes could carry shown as \xHH, so that one refusal is one line and sends the
// terminal no escape sequence. The programs' error lines go through it.
inline std::string terminal_line(const std::string& text) {
  static const char hex[] = "0123456789abcdef";
  std::string out;
  for (char c : text) {
    const auto u = static_cast<unsigned char>(c);
    if (u < 0x20 || u == 0x7f) out += "\\x", out += hex[u >> 4], out += hex[u & 15];
    else out += c;
  }
  return out;
}

// Text as XML or HTML character data or attribute value: its five special characters escaped
// (the .xmf sidecar, the run report).
inline std::string markup_escaped(const std::string& text) {
  std::string out;
  for (char c : text) {
    switch (c) {
    case '&': out += "&amp;"; break;
    case '<': out += "&lt;"; break;
    case '>': out += "&gt;"; break;
    case '"': out += "&quot;"; break;
    case '\'': out += "&#39;"; break;
    default: out += c;
    }
  }
  return out;
}

} // namespace tumble

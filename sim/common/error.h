#pragma once
// One error type for every bad input (case files, command lines, logs). Its message is the single
// line a user sees: "FILE: KEY: reason". Programs catch it in main, print it, and exit non-zero.
#include <stdexcept>
#include <string>

namespace tumble {

class InputError : public std::runtime_error {
public:
  explicit InputError(const std::string& message) : std::runtime_error(message) {}
};

} // namespace tumble

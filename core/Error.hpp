#pragma once
// Errors that end a run with one clear line. Every error flexlink raises on purpose is a
// flexlink::Error; the CLI prints what() and exits non-zero. Input errors carry the place they
// come from ("scene.yaml:12:5" or "--set time.steps").
#include <cstddef>
#include <stdexcept>
#include <string>
#include <string_view>

namespace flexlink {

class Error : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// Bad input: unknown key, wrong type, bad value. what() = "<where>: <message>".
class InputError : public Error {
 public:
  InputError(const std::string& where, const std::string& message);
};

// The linkage cannot assemble, passes a toggle position, or the motion is otherwise impossible.
class KinematicsError : public Error {
 public:
  using Error::Error;
};

// The numerical solution broke down (non-finite state, failed factorization, step too large).
class NumericalError : public Error {
 public:
  using Error::Error;
};

// A value echoed in an error message, made safe for one terminal line: control characters are
// written as escapes (\n, \t, \r, \xNN, and \x7f), and text longer than `max` characters is cut
// to its first `max` with "... (N characters)" appended. Bytes >= 0x80 (UTF-8) are kept.
std::string printable(std::string_view text, std::size_t max = 80);

}  // namespace flexlink

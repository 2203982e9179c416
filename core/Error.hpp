#pragma once
// Errors that end a run with one clear line. Every error flexlink raises on purpose is a
// flexlink::Error; the CLI prints what() and exits non-zero. Input errors carry the place they
// come from ("scene.yaml:12:5" or "--set time.steps").
#include <stdexcept>
#include <string>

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

}  // namespace flexlink

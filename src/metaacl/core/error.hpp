// Error types. Every error says what was wrong and with which value.
#pragma once

#include <stdexcept>
#include <string>

namespace metaacl {

// A bad argument, configuration value or input file (the user's to fix).
class InvalidArgument : public std::invalid_argument {
 public:
  using std::invalid_argument::invalid_argument;
};

// A numerical failure the algorithm could not recover from.
class NumericalError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

}  // namespace metaacl

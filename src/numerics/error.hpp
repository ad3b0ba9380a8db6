#pragma once
// The exception for invalid configuration, shared by every layer from numerics up
// (core/error.hpp adds the recoverable failures). Its message names what is wrong.
#include <stdexcept>

namespace graincal {

class ConfigError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

}  // namespace graincal

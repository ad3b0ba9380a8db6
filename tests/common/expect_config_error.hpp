#pragma once
// Asserts that f() throws a ConfigError with exactly this text.
#include <gtest/gtest.h>

#include <string>

#include "core/error.hpp"

namespace graincal::test_support {

template <class F>
void expect_config_error(F&& f, const std::string& message) {
  try {
    f();
    ADD_FAILURE() << "no ConfigError; expected: " << message;
  } catch (const ConfigError& e) {
    EXPECT_EQ(std::string(e.what()), message);
  }
}

}  // namespace graincal::test_support

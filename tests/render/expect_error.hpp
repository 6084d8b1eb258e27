#pragma once
// Bad input must give a one-line message that says what was wrong.
#include <stdexcept>
#include <string>

#include <gtest/gtest.h>

namespace render::testing {

// Runs `action`, which must throw `Error` with a one-line message containing `expected`.
template <typename Error = std::invalid_argument, typename Action>
void expect_error(Action&& action, const std::string& expected) {
  try {
    action();
    ADD_FAILURE() << "no exception; expected one saying '" << expected << "'";
  } catch (const Error& e) {
    const std::string message = e.what();
    EXPECT_NE(message.find(expected), std::string::npos) << message;
    EXPECT_EQ(message.find('\n'), std::string::npos) << message;
  }
}

}  // namespace render::testing

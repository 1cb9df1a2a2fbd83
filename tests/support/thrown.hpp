// What a call throws, for the tests of bad input: the ConfigError (a scenario's ScenarioError)
// whose file, line and key they check, or any exception's message.
#pragma once

#include <gtest/gtest.h>

#include <exception>
#include <string>

#include "sim/io/config_error.hpp"

namespace armtwin::test {

// Runs `f` and returns the ConfigError it throws; a test failure naming `input` if it throws none.
template <typename F>
sim::io::ConfigError config_error_of(F&& f, const std::string& input = "") {
  try {
    f();
  } catch (const sim::io::ConfigError& e) {
    return e;
  }
  ADD_FAILURE() << "no ConfigError thrown" << (input.empty() ? "" : " for:\n") << input;
  return sim::io::ConfigError("", 0, 0, "", "");
}

// Runs `f` and returns the message of the `E` it throws; a test failure if it throws none (an
// exception of another type goes on to the test).
template <typename E = std::exception, typename F>
std::string message_of(F&& f) {
  try {
    f();
  } catch (const E& e) {
    return e.what();
  }
  ADD_FAILURE() << "nothing thrown";
  return "";
}

}  // namespace armtwin::test

// The contract every reader under fuzzing keeps, as its check states it: an input either gives a
// value the check accepts or an error of the reader's own kind naming the input; any other
// exception, or a file left open, breaks it. No GoogleTest: the fuzzers include it too.
#pragma once

#include <exception>
#include <string>
#include <typeinfo>

#include "tests/support/fuzz_files.hpp"

namespace armtwin::test {

// `parse`'s outcome against the contract: "" if it kept it, else what broke. An `Error` is
// judged by `error_problem` (what is wrong with it, "" if nothing), a returned value by `check`
// (likewise). `what` names the input in the messages ("" for the whole input).
template <typename Error, typename Parse, typename ErrorProblem, typename Check>
std::string reader_contract(const char* error_name, const std::string& what, Parse parse,
                            ErrorProblem error_problem, Check check) {
  const std::string prefix = what.empty() ? "" : what + ": ";
  decltype(parse()) value;
  try {
    value = parse();
  } catch (const Error& e) {
    return error_problem(e);
  } catch (const std::exception& e) {
    return prefix + "threw " + typeid(e).name() + " instead of " + error_name + ": " + e.what();
  } catch (...) {
    return prefix + "threw something that is not a std::exception";
  }
  const std::string bad = check(value);
  return bad.empty() ? bad : (what.empty() ? "" : what + " ") + "accepted, but " + bad;
}

// `contract()`'s verdict, or "a file was left open" if it kept its contract but not its files.
template <typename Contract>
std::string closing_its_files(Contract contract) {
  const int fd = lowest_free_fd();
  const std::string error = contract();
  if (!error.empty()) return error;
  if (lowest_free_fd() != fd) return "a file was left open";
  return {};
}

}  // namespace armtwin::test

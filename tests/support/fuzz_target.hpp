// What every libFuzzer target of armtwin does with an input: its check returns what broke ("" if
// nothing), and a broken contract traps, so the fuzzer saves the input as a reproducer.
#pragma once

#include <cstdio>
#include <string>

namespace armtwin::test {

// LLVMFuzzerTestOneInput's result for the check's verdict on one input.
inline int fuzz_verdict(const char* reader, const std::string& error) {
  if (!error.empty()) {
    std::fprintf(stderr, "%s contract broken: %s\n", reader, error.c_str());
    __builtin_trap();
  }
  return 0;
}

}  // namespace armtwin::test

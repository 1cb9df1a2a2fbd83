// For a fuzz target whose reader reaches urdfdom (the URDF reader, and the scenario reader, as a
// scenario may name any file as its URDF). Include it in the target's one source file: it
// defines libFuzzer's and LeakSanitizer's hooks.
#pragma once

#include <console_bridge/console.h>

// urdfdom 3.0 leaks parts of a model it gives up on (inside urdf::parseURDF, not armtwin's code).
extern "C" const char* __lsan_default_suppressions() {
  return "leak:liburdfdom_model\n";
}

// urdfdom reports every parse problem on the console; millions of inputs need silence.
extern "C" int LLVMFuzzerInitialize(int*, char***) {
  console_bridge::setLogLevel(console_bridge::CONSOLE_BRIDGE_LOG_NONE);
  return 0;
}

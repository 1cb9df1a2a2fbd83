# Accuracy gates (docs/gates.md).
add_library(armtwin_experiments_gates gates.cpp gate_reports.cpp)
add_library(armtwin::experiments_gates ALIAS armtwin_experiments_gates)
target_link_libraries(armtwin_experiments_gates PUBLIC armtwin::experiments_runner)

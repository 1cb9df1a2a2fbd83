# The plot scripts the suite, the realism table and the tuner run, and the interpreter check
# they share.
add_library(armtwin_experiments_report python.cpp)
add_library(armtwin::experiments_report ALIAS armtwin_experiments_report)
target_link_libraries(armtwin_experiments_report PUBLIC armtwin::sim_io)

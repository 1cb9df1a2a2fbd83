# The realism table: recordings beside their synthetic twins (docs/realism.md).
add_library(armtwin_experiments_realism derivation.cpp disturbance_fit.cpp synthesis.cpp realism.cpp
                                        realism_report.cpp)
add_library(armtwin::experiments_realism ALIAS armtwin_experiments_realism)
target_link_libraries(armtwin_experiments_realism
  PUBLIC armtwin::experiments armtwin::sim_truth armtwin::sim_sensors armtwin::sim_world
         nlohmann_json::nlohmann_json
  PRIVATE armtwin::firmware_fusion_file armtwin::experiments_report armtwin::experiments_runner
          armtwin::sim_io)


# The live digital twin: the host side of the system (docs/twin.md).
find_package(Threads REQUIRED)
# The receiving core (no MuJoCo, no GL): what the fuzzer and the web view build on.
add_library(armtwin_experiments_twin_ingest
  heading_alignment.cpp
  ingest.cpp
  live_feed.cpp)
add_library(armtwin::experiments_twin_ingest ALIAS armtwin_experiments_twin_ingest)
target_link_libraries(armtwin_experiments_twin_ingest PUBLIC armtwin::root armtwin::firmware Threads::Threads
                      nlohmann_json::nlohmann_json Eigen3::Eigen)

# Sources, the receive loop, recording, the MuJoCo mirror, the simulated device and scoring.
add_library(armtwin_experiments_twin
  byte_source.cpp
  raw_log.cpp
  recording.cpp
  session.cpp
  receive_loop.cpp
  render_input.cpp
  arm_mirror.cpp
  live_mirror.cpp
  device.cpp
  score.cpp
  truth_match.cpp)
add_library(armtwin::experiments_twin ALIAS armtwin_experiments_twin)
target_link_libraries(armtwin_experiments_twin PUBLIC armtwin::experiments_twin_ingest
                      armtwin::experiments_runner armtwin::sim_render armtwin::sim_io)

# The live web view (served on localhost).
add_subdirectory(web)

# The live digital twin: the host side of the system (docs/twin.md).
find_package(Threads REQUIRED)
add_library(armtwin_experiments_twin
  ingest.cpp
  live_feed.cpp)
add_library(armtwin::experiments_twin ALIAS armtwin_experiments_twin)
target_link_libraries(armtwin_experiments_twin PUBLIC armtwin::root armtwin::firmware Threads::Threads)

# The live web view (served on localhost).
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/web/CMakeLists.txt)
  add_subdirectory(web)
endif()

# The twin's live web view: a small HTTP server on localhost (cpp-httplib) with one page.
#
# Debian 12's libcpp-httplib-dev (0.11.4) ships no CMake package (find_package(httplib) fails);
# it ships cpp-httplib.pc, and a compiled library whose class layouts depend on the three
# CPPHTTPLIB_*_SUPPORT definitions in that file's Cflags. So pkg-config it is: its imported target
# carries those definitions to every file that includes httplib.h.
find_package(PkgConfig REQUIRED)
pkg_check_modules(ARMTWIN_HTTPLIB REQUIRED IMPORTED_TARGET GLOBAL cpp-httplib)
add_library(armtwin::httplib ALIAS PkgConfig::ARMTWIN_HTTPLIB)

# index.html goes into the binary as a raw string, generated at build time, so the server has no
# run-time file dependency and an edit to the page rebuilds it.
set(ARMTWIN_WEB_PAGE_CPP ${CMAKE_CURRENT_BINARY_DIR}/index_html.cpp)
add_custom_command(
  OUTPUT ${ARMTWIN_WEB_PAGE_CPP}
  COMMAND ${CMAKE_COMMAND} -DIN=${CMAKE_CURRENT_SOURCE_DIR}/index.html -DOUT=${ARMTWIN_WEB_PAGE_CPP}
          -P ${CMAKE_CURRENT_SOURCE_DIR}/embed_text.cmake
  DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/index.html ${CMAKE_CURRENT_SOURCE_DIR}/embed_text.cmake
  COMMENT "Embedding experiments/twin/web/index.html"
  VERBATIM)

add_library(armtwin_experiments_twin_web web_view.cpp web_json.cpp device_view.cpp ${ARMTWIN_WEB_PAGE_CPP})
add_library(armtwin::experiments_twin_web ALIAS armtwin_experiments_twin_web)
# httplib stays PRIVATE: web_view.hpp does not include it, so users need none of its flags.
# experiments_twin for the session's node_status_json (/api/status carries what stats.json does)
# and the simulated device's frames (device_view.hpp).
target_link_libraries(armtwin_experiments_twin_web
  PUBLIC armtwin::experiments_twin armtwin::models
  PRIVATE armtwin::httplib nlohmann_json::nlohmann_json)

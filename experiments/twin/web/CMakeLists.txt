# The twin's live web view: a small HTTP server on localhost (cpp-httplib) with one page.
#
# Debian 12's libcpp-httplib-dev (0.11.4) ships no CMake package (find_package(httplib) fails);
# it ships cpp-httplib.pc, and a compiled library whose class layouts depend on the three
# CPPHTTPLIB_*_SUPPORT definitions in that file's Cflags. So pkg-config it is: its imported target
# carries those definitions to every file that includes httplib.h.
find_package(PkgConfig REQUIRED)
pkg_check_modules(ARMTWIN_HTTPLIB REQUIRED IMPORTED_TARGET GLOBAL cpp-httplib)
add_library(armtwin::httplib ALIAS PkgConfig::ARMTWIN_HTTPLIB)

# The page (index.html and its scripts) goes into the binary as raw strings, generated at build
# time, so the server has no run-time file dependency and an edit to the page rebuilds it.
set(ARMTWIN_WEB_PAGE_FILES index.html state.js scene.js plots.js status.js)
set(ARMTWIN_WEB_PAGE_CPP ${CMAKE_CURRENT_BINARY_DIR}/page_files.cpp)
list(TRANSFORM ARMTWIN_WEB_PAGE_FILES PREPEND ${CMAKE_CURRENT_SOURCE_DIR}/ OUTPUT_VARIABLE _armtwin_web_page_paths)
string(REPLACE ";" "," _armtwin_web_page_names "${ARMTWIN_WEB_PAGE_FILES}")
add_custom_command(
  OUTPUT ${ARMTWIN_WEB_PAGE_CPP}
  COMMAND ${CMAKE_COMMAND} -DDIR=${CMAKE_CURRENT_SOURCE_DIR} -DFILES=${_armtwin_web_page_names}
          -DOUT=${ARMTWIN_WEB_PAGE_CPP} -P ${CMAKE_CURRENT_SOURCE_DIR}/embed_text.cmake
  DEPENDS ${_armtwin_web_page_paths} ${CMAKE_CURRENT_SOURCE_DIR}/embed_text.cmake
  COMMENT "Embedding experiments/twin/web/index.html and its scripts"
  VERBATIM)

add_library(armtwin_experiments_twin_web web_view.cpp http_server.cpp web_json.cpp device_view.cpp
  ${ARMTWIN_WEB_PAGE_CPP})
add_library(armtwin::experiments_twin_web ALIAS armtwin_experiments_twin_web)
# httplib stays PRIVATE: web_view.hpp does not include it, so users need none of its flags.
# experiments_twin for the session's node_status_json (/api/status carries what stats.json does)
# and the simulated device's frames (device_view.hpp).
target_link_libraries(armtwin_experiments_twin_web
  PUBLIC armtwin::experiments_twin armtwin::models
  PRIVATE armtwin::httplib nlohmann_json::nlohmann_json)

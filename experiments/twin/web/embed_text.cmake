# cmake -DDIR=<folder> -DFILES=<name,name,...> -DOUT=<file.cpp> -P embed_text.cmake
# Writes OUT defining armtwin::experiments::twin::web_detail::kPageFiles (page_files.hpp): each
# file of DIR by its name, its text as a raw string literal. (The names come comma-separated: a
# list's semicolons would split the command line.)
string(REPLACE "," ";" names "${FILES}")
set(delim "armtwin_embed")
set(table "")
foreach(name IN LISTS names)
  file(READ ${DIR}/${name} text)
  string(FIND "${text}" ")${delim}\"" clash)
  if(NOT clash EQUAL -1)
    message(FATAL_ERROR "${DIR}/${name} contains the raw-string delimiter )${delim}\"")
  endif()
  string(APPEND table "    {\"${name}\", R\"${delim}(${text})${delim}\"},\n")
endforeach()
file(WRITE ${OUT}.tmp
  "// Generated from ${DIR}/{${FILES}} by embed_text.cmake; edit those files instead.\n"
  "#include \"experiments/twin/web/page_files.hpp\"\n"
  "namespace armtwin::experiments::twin::web_detail {\n"
  "const PageFile kPageFiles[] = {\n${table}};\n"
  "const std::size_t kPageFileCount = sizeof kPageFiles / sizeof kPageFiles[0];\n"
  "}  // namespace armtwin::experiments::twin::web_detail\n")
file(RENAME ${OUT}.tmp ${OUT})

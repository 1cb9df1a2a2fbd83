# cmake -DIN=<text file> -DOUT=<file.cpp> -P embed_text.cmake
# Writes OUT defining armtwin::experiments::twin::web_detail::kIndexHtml as a raw string literal.
file(READ ${IN} text)
set(delim "armtwin_embed")
string(FIND "${text}" ")${delim}\"" clash)
if(NOT clash EQUAL -1)
  message(FATAL_ERROR "${IN} contains the raw-string delimiter )${delim}\"")
endif()
file(WRITE ${OUT}.tmp
  "// Generated from ${IN} by embed_text.cmake; edit that file instead.\n"
  "namespace armtwin::experiments::twin::web_detail {\n"
  "extern const char kIndexHtml[];\n"
  "const char kIndexHtml[] = R\"${delim}(${text})${delim}\";\n"
  "}  // namespace armtwin::experiments::twin::web_detail\n")
file(RENAME ${OUT}.tmp ${OUT})

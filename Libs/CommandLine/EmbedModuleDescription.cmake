# Writes HEADER declaring `inline constexpr const char* NAMEXML` holding the text of XML.
file(READ "${XML}" content)
set(delimiter "URAFT_XML")
string(FIND "${content}" ")${delimiter}\"" clash)
if(NOT clash EQUAL -1)
  message(FATAL_ERROR "${XML} contains the raw-string delimiter")
endif()
file(WRITE "${HEADER}.tmp"
  "// Generated from ${XML}; do not edit.\n#pragma once\n\ninline constexpr const char* ${NAME}XML = R\"${delimiter}(${content})${delimiter}\";\n")
file(RENAME "${HEADER}.tmp" "${HEADER}")

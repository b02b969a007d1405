# Writes OUT, a header holding the viewer page's script and style (formation view) as raw
# string literals, so that the command carries them and the page needs no other file.
# cmake -DOUT=view_assets.hpp -DSCRIPT=viewer.js -DSTYLE=viewer.css -P embed_view.cmake
file(READ "${SCRIPT}" script)
file(READ "${STYLE}" style)
foreach(part script style)
  string(FIND "${${part}}" ")FORMATIONVIEW\"" bad)
  if(NOT bad EQUAL -1)
    message(FATAL_ERROR "${part} holds the raw string's closing delimiter")
  endif()
endforeach()
file(WRITE "${OUT}.tmp"
  "#pragma once\n// Generated from apps/formation/view/ by cmake/embed_view.cmake; do not edit.\n"
  "#include <string_view>\nnamespace formation::cli::view_assets {\n"
  "inline constexpr std::string_view kScript = R\"FORMATIONVIEW(${script})FORMATIONVIEW\";\n"
  "inline constexpr std::string_view kStyle = R\"FORMATIONVIEW(${style})FORMATIONVIEW\";\n"
  "}  // namespace formation::cli::view_assets\n")
file(COPY_FILE "${OUT}.tmp" "${OUT}" ONLY_IF_DIFFERENT)
file(REMOVE "${OUT}.tmp")

# The Doxygen API reference of the public headers (include/pkm), from their
# `///` comments: target `docs`, HTML in <build>/docs/api/html/index.html.
# Not part of `all`. Documentation errors (an unknown command, an unclosed tag,
# a \param that names no parameter) are errors: WARN_AS_ERROR = FAIL_ON_WARNINGS,
# and scripts/test.sh builds the target in its own docs stage. Undocumented members are
# not warned about (the headers document what a user needs, docs/ the rest).
# Skipped with a message when doxygen (Debian package `doxygen`) is missing.
option(PKM_BUILD_DOCS "Add the `docs` target (Doxygen API reference) when doxygen is found" ON)
if(NOT PKM_BUILD_DOCS)
  return()
endif()
find_package(Doxygen 1.9 QUIET)
if(NOT DOXYGEN_FOUND)
  message(STATUS "pkmcore: doxygen not found, no `docs` target (apt install doxygen)")
  return()
endif()
set(PKM_DOXYGEN_OUTPUT_DIR "${PROJECT_BINARY_DIR}/docs/api")
configure_file("${PROJECT_SOURCE_DIR}/docs/Doxyfile.in" "${PROJECT_BINARY_DIR}/Doxyfile" @ONLY)
add_custom_target(docs
  COMMAND "${CMAKE_COMMAND}" -E make_directory "${PKM_DOXYGEN_OUTPUT_DIR}"
  COMMAND Doxygen::doxygen "${PROJECT_BINARY_DIR}/Doxyfile"
  WORKING_DIRECTORY "${PROJECT_SOURCE_DIR}"
  COMMENT "Doxygen API reference: ${PKM_DOXYGEN_OUTPUT_DIR}/html/index.html"
  VERBATIM)

# Warnings for targets built in this project (never put on exported targets;
# PKM_WARNINGS_AS_ERRORS=ON in the `ci` and `firmware` presets).
function(pkm_set_warnings target)
  target_compile_options(${target} PRIVATE -Wall -Wextra -Wpedantic)
  # GCC 12 (Debian 12) reports -Wrestrict inside libstdc++ for
  # `"literal" + std::string` at -O2/-O3, a false positive fixed in later
  # releases (GCC bug 105651). Off for GCC before 13 only.
  if(CMAKE_CXX_COMPILER_ID STREQUAL "GNU" AND CMAKE_CXX_COMPILER_VERSION VERSION_LESS 13)
    target_compile_options(${target} PRIVATE -Wno-restrict)
  endif()
  if(PKM_WARNINGS_AS_ERRORS)
    target_compile_options(${target} PRIVATE -Werror)
  endif()
endfunction()

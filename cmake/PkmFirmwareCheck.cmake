# pkm_core_firmware_check — proof that the core builds the way a firmware
# project builds it: one generated translation unit that includes every public
# header of pkm::core (include/pkm/core, prs3, delta and their aggregate
# headers, globbed at configure time: pkm_core's file set) and instantiates the
# hot-path kinematics for double, compiled with -fno-exceptions -fno-rtti and
# linked. Enabled by
# -DPKM_FIRMWARE_CHECK=ON (the `firmware` preset, scripts/test.sh stage 3).

# Exactly the headers pkm::core installs (its HEADERS file set, globbed with
# CONFIGURE_DEPENDS in the top-level CMakeLists.txt).
get_target_property(_pkm_fw_headers pkm_core HEADER_SET)
list(SORT _pkm_fw_headers)

set(PKM_FIRMWARE_CHECK_INCLUDES "")
foreach(_header IN LISTS _pkm_fw_headers)
  file(RELATIVE_PATH _rel ${PROJECT_SOURCE_DIR}/include ${_header})
  string(APPEND PKM_FIRMWARE_CHECK_INCLUDES "#include \"${_rel}\"\n")
endforeach()
list(LENGTH _pkm_fw_headers PKM_FIRMWARE_CHECK_HEADER_COUNT)

# configure_file rewrites the output only when its content changes.
configure_file(${CMAKE_CURRENT_LIST_DIR}/pkm_core_firmware_check.cpp.in
  ${CMAKE_CURRENT_BINARY_DIR}/pkm_core_firmware_check.cpp @ONLY)

add_executable(pkm_core_firmware_check ${CMAKE_CURRENT_BINARY_DIR}/pkm_core_firmware_check.cpp)
target_link_libraries(pkm_core_firmware_check PRIVATE pkm::core)
# Also set here (not only through CMAKE_CXX_FLAGS) so the target means the
# same thing in any build tree.
target_compile_options(pkm_core_firmware_check PRIVATE -fno-exceptions -fno-rtti)
pkm_set_warnings(pkm_core_firmware_check)
message(STATUS "pkm_core_firmware_check: ${PKM_FIRMWARE_CHECK_HEADER_COUNT} public core headers, "
               "-fno-exceptions -fno-rtti")

enable_testing()
add_test(NAME pkm_core_firmware_check COMMAND pkm_core_firmware_check)
set_tests_properties(pkm_core_firmware_check PROPERTIES LABELS firmware)

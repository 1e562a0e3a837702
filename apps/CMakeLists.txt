# The `pkm` command-line tool: one binary, CLI11 subcommands (apps are thin).
find_package(CLI11 REQUIRED)
file(GLOB PKM_APP_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/pkm/*.cpp)
# `pkm excite` / `pkm identify` (ident.cpp) need pkm::ident (PKM_BUILD_IDENT).
if(NOT TARGET pkm_ident)
  list(FILTER PKM_APP_SOURCES EXCLUDE REGEX "/ident\\.cpp$")
endif()
add_executable(pkm ${PKM_APP_SOURCES})
target_link_libraries(pkm PRIVATE pkm::core pkm_io CLI11::CLI11)
pkm_set_warnings(pkm)
install(TARGETS pkm RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
target_compile_definitions(pkm PRIVATE
  PKM_VERSION="${PROJECT_VERSION}"
  PKM_SOURCE_ROBOT_DIR="${PROJECT_SOURCE_DIR}/config/robots"
  PKM_INSTALL_ROBOT_DIR="${CMAKE_INSTALL_FULL_DATADIR}/pkmcore/robots")
# `pkm sim` (sim.cpp): forward dynamics with IDA or the minimal-coordinate ODE.
target_link_libraries(pkm PRIVATE pkm_sim)
# `pkm drive-sim` (drive_sim.cpp): simulated CiA 402 drives over socketcand.
target_link_libraries(pkm PRIVATE pkm_can)
# `pkm run` (run.cpp): the run-assembly layer (loop, plants, CAN rig).
target_link_libraries(pkm PRIVATE pkm_runs pkm_rt pkm_sim)
if(TARGET pkm_ident)
  target_link_libraries(pkm PRIVATE pkm_ident)
  target_compile_definitions(pkm PRIVATE PKM_HAVE_IDENT=1)
endif()

# `cmake --install BUILD --prefix PREFIX` installs what an out-of-tree tactic needs:
#   PREFIX/bin/tacsim                       the simulator (it exports the core's symbols)
#   PREFIX/share/tacsim/models, scenes      the shipped data (vehicle and plant models, worlds,
#                                           the thesis and example scenes), found by the binary
#                                           relative to itself (src/common/paths.h DataDir)
#   PREFIX/include/tacsim/src/**.h          the core's headers, included as "src/tactic/tactic.h"
#   PREFIX/include/tacsim/controllers/...   the built-ins' building blocks a plug-in may use
#                                           (controllers/README.md, "Building blocks")
#   PREFIX/lib/cmake/tacsim/                the CMake package: find_package(tacsim) gives the
#                                           target tacsim::core and tacsim_add_plugin(), and
#                                           tacsim::testing (tests/CMakeLists.txt installs it)
include(CMakePackageConfigHelpers)
include(GNUInstallDirs)
install(TARGETS tacsim RUNTIME DESTINATION "${CMAKE_INSTALL_BINDIR}")
# share/tacsim must stay ../share/tacsim of bin/ (DataDir looks there).
install(DIRECTORY "${PROJECT_SOURCE_DIR}/models" "${PROJECT_SOURCE_DIR}/scenes"
        DESTINATION "${CMAKE_INSTALL_DATADIR}/tacsim")
install(DIRECTORY "${PROJECT_SOURCE_DIR}/src/" DESTINATION "${CMAKE_INSTALL_INCLUDEDIR}/tacsim/src"
        FILES_MATCHING PATTERN "*.h")
foreach(h encircle/polar.h encircle/target_estimator.h encircle/separation.h encircle/plant_observer.h team_keys.h)
  get_filename_component(d "${h}" DIRECTORY)
  install(FILES "${PROJECT_SOURCE_DIR}/controllers/${h}" DESTINATION "${CMAKE_INSTALL_INCLUDEDIR}/tacsim/controllers/${d}")
endforeach()
set(TACSIM_CMAKE_DIR "${CMAKE_INSTALL_LIBDIR}/cmake/tacsim")
configure_package_config_file("${PROJECT_SOURCE_DIR}/cmake/tacsimConfig.cmake.in"
                              "${PROJECT_BINARY_DIR}/tacsimConfig.cmake"
                              INSTALL_DESTINATION "${TACSIM_CMAKE_DIR}"
                              PATH_VARS CMAKE_INSTALL_INCLUDEDIR CMAKE_INSTALL_BINDIR CMAKE_INSTALL_LIBDIR)
write_basic_package_version_file("${PROJECT_BINARY_DIR}/tacsimConfigVersion.cmake"
                                 COMPATIBILITY ExactVersion)
install(FILES "${PROJECT_BINARY_DIR}/tacsimConfig.cmake" "${PROJECT_BINARY_DIR}/tacsimConfigVersion.cmake"
        DESTINATION "${TACSIM_CMAKE_DIR}")

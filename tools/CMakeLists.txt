# Thin mains only: the logic lives in src/ and controllers/.
file(GLOB TACSIM_CLI_SOURCES CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/cli/*.cc")
add_executable(tacsim ${TACSIM_CLI_SOURCES})
target_link_libraries(tacsim PRIVATE tacsim_controllers CLI11::CLI11)
# Tactic plug-ins (src/tactic/plugin.h) call into the core of the binary that loads them: the
# binary exports its symbols and holds every object of the core, used by tacsim itself or not.
set_target_properties(tacsim PROPERTIES ENABLE_EXPORTS ON)
# The built-in tactics too: their building blocks are a supported API for plug-ins
# (controllers/README.md, "Building blocks").
target_link_options(tacsim PRIVATE "LINKER:--whole-archive" ${TACSIM_MODULE_ARCHIVES} "$<TARGET_FILE:tacsim_controllers>"
                    "LINKER:--no-whole-archive")

# Prop-wash model-vs-measurement table (tools/aero_calibration.sh; logic in src/aero/calibration.cc).
add_executable(aero_calibration aero_calibration.cc)
target_link_libraries(aero_calibration PRIVATE tacsim_core)

# tacsim_module(NAME [DEPS folder...]): the static library tacsim_NAME of src/NAME/ and its subfolders (an INTERFACE
# library if the folder has headers only). DEPS must name folders declared before, so the
# dependency graph is acyclic by construction; the include check (check_layering.cmake) makes
# the sources keep to it.
set(TACSIM_MODULE_TARGETS "")
set(TACSIM_MODULE_ARCHIVES "")  # $<TARGET_FILE> of every static one (the binary, tacsim::testing)
set(TACSIM_MODULE_GRAPH "")
function(tacsim_module name)
  cmake_parse_arguments(M "" "" "DEPS" ${ARGN})
  set(closure ${name})
  foreach(d ${M_DEPS})
    if(NOT TARGET tacsim_${d})
      message(FATAL_ERROR "tacsim_module(${name}): DEPS ${d} is not declared before ${name} "
                          "(declare folders in dependency order; a cycle is not allowed)")
    endif()
    list(APPEND closure ${TACSIM_CLOSURE_${d}})
  endforeach()
  list(REMOVE_DUPLICATES closure)
  set(TACSIM_CLOSURE_${name} ${closure} PARENT_SCOPE)
  file(GLOB_RECURSE srcs CONFIGURE_DEPENDS "${PROJECT_SOURCE_DIR}/src/${name}/*.cc")
  set(deps "")
  foreach(d ${M_DEPS})
    list(APPEND deps tacsim_${d})
  endforeach()
  if(srcs)
    add_library(tacsim_${name} STATIC ${srcs})
    target_link_libraries(tacsim_${name} PUBLIC ${deps})
    set(TACSIM_MODULE_ARCHIVES ${TACSIM_MODULE_ARCHIVES} "$<TARGET_FILE:tacsim_${name}>" PARENT_SCOPE)
  else()
    add_library(tacsim_${name} INTERFACE)
    target_link_libraries(tacsim_${name} INTERFACE ${deps})
  endif()
  set(TACSIM_MODULE_TARGETS ${TACSIM_MODULE_TARGETS} tacsim_${name} PARENT_SCOPE)
  string(REPLACE ";" "," allowed "${closure}")
  set(TACSIM_MODULE_GRAPH "${TACSIM_MODULE_GRAPH}${name}=${allowed}|" PARENT_SCOPE)
endfunction()

# After the last tacsim_module(): external libraries (through tacsim_common, which every folder
# depends on) and the build-time include check every folder waits for.
function(tacsim_finish_modules)
  target_include_directories(tacsim_common PUBLIC "${PROJECT_SOURCE_DIR}")
  target_compile_definitions(tacsim_common PUBLIC TACSIM_SOURCE_DIR="${TACSIM_SOURCE_DIR}")
  target_link_libraries(tacsim_common PUBLIC mujoco::mujoco Eigen3::Eigen yaml-cpp spdlog::spdlog
                        PkgConfig::TINYXML2 ${CMAKE_DL_LIBS})
  # OSMesa: its header only; src/render/gl_context.cc opens the library when a frame is drawn.
  target_include_directories(tacsim_common PUBLIC ${OSMESA_INCLUDE_DIRS})
  file(GLOB_RECURSE files CONFIGURE_DEPENDS "${PROJECT_SOURCE_DIR}/src/*.h" "${PROJECT_SOURCE_DIR}/src/*.cc")
  set(stamp "${PROJECT_BINARY_DIR}/layering.stamp")
  add_custom_command(
    OUTPUT "${stamp}"
    COMMAND "${CMAKE_COMMAND}" "-DROOT=${PROJECT_SOURCE_DIR}" "-DGRAPH=${TACSIM_MODULE_GRAPH}"
            "-DSTAMP=${stamp}" -P "${PROJECT_SOURCE_DIR}/cmake/check_layering.cmake"
    DEPENDS ${files} "${PROJECT_SOURCE_DIR}/cmake/check_layering.cmake"
    COMMENT "Checking the include layering of src/"
    VERBATIM)
  add_custom_target(tacsim_layering DEPENDS "${stamp}")
  foreach(t ${TACSIM_MODULE_TARGETS})
    add_dependencies(${t} tacsim_layering)
  endforeach()
endfunction()

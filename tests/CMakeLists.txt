find_package(GTest REQUIRED)
include(GoogleTest)

# The tactic test harness (tests/harness/tactic_harness.h), linked into every test program.
add_library(tacsim_test_harness STATIC harness/tactic_harness.cc)
target_link_libraries(tacsim_test_harness PUBLIC tacsim_controllers)
# Any MuJoCo warning fails the test that raised it (tests/harness/mujoco_warnings.h): an object
# library, so its handler is in every test program whether or not the program names it.
add_library(tacsim_mujoco_warnings OBJECT harness/mujoco_warnings.cc)
target_link_libraries(tacsim_mujoco_warnings PUBLIC mujoco::mujoco GTest::gtest)
target_include_directories(tacsim_mujoco_warnings PUBLIC "${PROJECT_SOURCE_DIR}")

# One GoogleTest program per folder of tests/ (mirroring src/ and controllers/).
file(GLOB TACSIM_TEST_DIRS LIST_DIRECTORIES true CONFIGURE_DEPENDS "${CMAKE_CURRENT_SOURCE_DIR}/*")
foreach(dir ${TACSIM_TEST_DIRS})
  get_filename_component(name "${dir}" NAME)
  if(IS_DIRECTORY "${dir}" AND NOT name MATCHES "^(bench|fuzz|harness)$")
    file(GLOB_RECURSE srcs CONFIGURE_DEPENDS "${dir}/*_test.cc")
    if(srcs)
      add_executable(${name}_test ${srcs})
      target_link_libraries(${name}_test PRIVATE tacsim_test_harness tacsim_mujoco_warnings GTest::gtest GTest::gtest_main)
      target_compile_definitions(${name}_test PRIVATE TACSIM_BINARY_DIR="${CMAKE_BINARY_DIR}")
      # tests/sim and tests/plugin run the real CLI binary.
      if(name STREQUAL "sim" OR name STREQUAL "plugin")
        add_dependencies(${name}_test tacsim)
      endif()
      gtest_discover_tests(${name}_test DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 600)
    endif()
  endif()
endforeach()

# Sweeps on real distributed engines: the same SPEC through a single-node Slurm job array and
# through GNU parallel --sshlogin to an sshd on 127.0.0.1, merged sweep.csv and every log.csv
# compared with the local run (tools/sweep_cluster.sh). Skipped (exit 77) where the daemons are
# not installed (bash tools/deps.sh --cluster) or cannot start; it uses ports 16817, 16818, 12222.
add_test(NAME SweepCluster.SlurmArrayAndSshMatchTheLocalRun
         COMMAND bash "${CMAKE_SOURCE_DIR}/tools/sweep_cluster.sh" --no-install
                 --out "${CMAKE_BINARY_DIR}/sweep_cluster" --tacsim "$<TARGET_FILE:tacsim>")
set_tests_properties(SweepCluster.SlurmArrayAndSshMatchTheLocalRun PROPERTIES
                     SKIP_RETURN_CODE 77 TIMEOUT 600 RESOURCE_LOCK cluster_ports)

# tests/layering runs the build's include check with the module graph of CMakeLists.txt.
if(TARGET layering_test)
  target_compile_definitions(layering_test PRIVATE TACSIM_MODULE_GRAPH="${TACSIM_MODULE_GRAPH}")
endif()

# Plug-in libraries for tests/plugin (fixture_plugin.cc), one per kind.
if(TARGET plugin_test)
  set(kinds good duplicate abi noentry bad)
  foreach(i RANGE 1 5)
    math(EXPR j "${i} - 1")
    list(GET kinds ${j} kind)
    add_library(fixture_${kind} MODULE plugin/fixture_plugin.cc)
    target_compile_definitions(fixture_${kind} PRIVATE FIXTURE_KIND=${i})
    target_include_directories(fixture_${kind} PRIVATE "${PROJECT_SOURCE_DIR}")
    target_link_libraries(fixture_${kind} PRIVATE Eigen3::Eigen yaml-cpp)
    set_target_properties(fixture_${kind} PROPERTIES PREFIX "" LIBRARY_OUTPUT_DIRECTORY "${CMAKE_CURRENT_BINARY_DIR}/fixtures")
    add_dependencies(plugin_test fixture_${kind})
  endforeach()
  target_compile_definitions(plugin_test PRIVATE TACSIM_FIXTURE_DIR="${CMAKE_CURRENT_BINARY_DIR}/fixtures")
endif()

if(TACSIM_BUILD_BENCH)
  add_subdirectory(bench)
endif()

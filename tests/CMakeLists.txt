# SPDX-License-Identifier: Apache-2.0
if(CELLNET_BUILD_TESTS)
  find_package(GTest REQUIRED)
  include(GoogleTest)

  # One gtest binary of every test_*.cpp in the calling folder; each case becomes its own ctest test.
  configure_file(support/tree_dirs.cpp.in ${CMAKE_CURRENT_BINARY_DIR}/tree_dirs.cpp @ONLY)
  function(cellnet_add_test_binary name label)
    file(GLOB sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/test_*.cpp)
    add_executable(${name} ${sources} ${CMAKE_BINARY_DIR}/tests/tree_dirs.cpp)
    target_link_libraries(${name} PRIVATE GTest::gtest_main cellnet_warnings ${ARGN})
    target_include_directories(${name} PRIVATE ${CMAKE_SOURCE_DIR}/tests/support)
    # CELLNET_SOURCE_DIR and CELLNET_BINARY_DIR, kept out of the command line (see tree_dirs.hpp).
    target_compile_options(${name} PRIVATE "SHELL:-include ${CMAKE_SOURCE_DIR}/tests/support/tree_dirs.hpp")
    # Soak tests (suites named Soak*: a thousand reloads, a hundred kills) carry the label soak, which the
    # default run leaves out and `tools/test.sh --soak` runs.
    set(soak "Soak*")
    # The carrying cell's four controllers on four hosts under a kill -9 takes minutes (a whole run to compare
    # with, the split run with device processes, the kill and resume): soak in both trees; the two-host kill
    # test (CliSplitHosts.AControllerKilled*) is its short version in the default run.
    string(APPEND soak ":CliSplitHosts.CarryingCellOnFourHostsResumes*")
    if(CELLNET_ENABLE_ASAN)
      # Under the sanitizers the carrying cell split over several controllers takes 70-85 s a test, and the
      # longest whole carrying runs 35-55 s; the main tree runs them by default, and the short split tests (two
      # controllers, the same transports) and the other carrying runs stay here.
      string(APPEND soak ":CliSplitHosts.CarryingCellOnFourHosts*:CliSplitRun.CarryingTask*:CliSplitDds.CarryingTask*")
      string(APPEND soak ":CarryingSim.TheMobileRobotDeliversEveryPart*:CarryingSim.EveryDeviceInItsOwnProcess*")
      string(APPEND soak ":CarryingSim.TheMobileRobotDrivesOnItsEstimate*")
      # The articulated arm's simulation falls behind the cell clock there at load 15 and more
      # (timeout:grasp); its kinematics and arm-cell tests stay in the default run.
      string(APPEND soak ":Presets/CarryingSimArticulated.*")
      # The two biggest generated contest models take 60-180 s there; ResAllocation-PT-R050C002 stays.
      string(APPEND soak ":Models/MccTooBig.*/ResAllocation_PT_R100C002:Models/MccTooBig.*/SharedMemory_PT_000100")
    endif()
    gtest_discover_tests(${name} TEST_FILTER "-${soak}" DISCOVERY_TIMEOUT 60 PROPERTIES LABELS ${label})
    gtest_discover_tests(${name} TEST_FILTER "${soak}" DISCOVERY_TIMEOUT 60 PROPERTIES LABELS soak TIMEOUT 3600)
  endfunction()
  add_subdirectory(base)
  add_subdirectory(net)
  add_subdirectory(engine)
  add_subdirectory(analysis)
  add_subdirectory(runtime)
  add_subdirectory(tools)
  add_subdirectory(plugins)
  add_subdirectory(schema)
  add_subdirectory(install)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/ipc/CMakeLists.txt)
    add_subdirectory(ipc)
  endif()
  if(CELLNET_BUILD_BENCHMARKS AND NOT CELLNET_ENABLE_ASAN)
    add_subdirectory(bench)
  endif()
endif()
add_subdirectory(fuzz)

find_package(GTest REQUIRED)
include(GoogleTest)

# Where the shared research meshes live (tests skip, saying so, when it is absent).
get_filename_component(POLYCUBE_SHARED_DIR_DEFAULT "${PROJECT_SOURCE_DIR}/../shared" ABSOLUTE)
set(POLYCUBE_SHARED_DIR "${POLYCUBE_SHARED_DIR_DEFAULT}" CACHE PATH "Folder holding data/meshes and data/bad")

# Few executables on purpose: every CGAL translation unit costs 35-60 s and ~1.5 GB to compile.
# `polycube_add_test(name [TIMEOUT seconds] [COST cost])`: one executable, its tests discovered
# (TIMEOUT 900 s by default; ctest -j starts the tests of the highest COST first).
function(polycube_add_test name)
  cmake_parse_arguments(PAT "" "TIMEOUT;COST" "" ${ARGN})
  if(NOT PAT_TIMEOUT)
    set(PAT_TIMEOUT 900)
  endif()
  if(NOT PAT_COST)
    set(PAT_COST 0)
  endif()
  add_executable(${name} ${name}.cpp)
  target_link_libraries(${name} PRIVATE Polycube GTest::gtest_main)
  # keep CGAL preconditions/assertions on in Release
  target_compile_definitions(${name} PRIVATE CGAL_DEBUG
    POLYCUBE_SHARED_DIR="${POLYCUBE_SHARED_DIR}"
    POLYCUBE_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    POLYCUT_EXECUTABLE="$<TARGET_FILE:polycut>")
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT ${PAT_TIMEOUT} COST ${PAT_COST})
endfunction()

foreach(t test_graph_cut test_input test_segmentation test_labeling test_polycube test_polycut_command
        test_boundary_optimization)
  if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/${t}.cpp)
    polycube_add_test(${t})
  endif()
endforeach()
if(TARGET test_polycube)
  target_sources(test_polycube PRIVATE test_plane_order.cpp)
  target_link_libraries(test_polycube PRIVATE Polycube_tetgen)
endif()
if(TARGET test_boundary_optimization)
  target_link_libraries(test_boundary_optimization PRIVATE Polycube_tetgen)
endif()
if(TARGET test_polycut_command)
  add_dependencies(test_polycut_command polycut)
endif()
# the chain of candidate PolyCubes on the embedded mesh (13-16 min on 2 cores): a longer timeout,
# and started first so that the other tests run beside it
polycube_add_test(test_polycut_chain TIMEOUT 2400 COST 10000)
add_dependencies(test_polycut_chain polycut)

# A project of a user's own finds the installed package with find_package(CGAL_Polycube).
add_test(NAME find_package_consumer
  COMMAND ${CMAKE_COMMAND} -DBUILD=${PROJECT_BINARY_DIR} -DSRC=${PROJECT_SOURCE_DIR}/examples/find_package
          -DWORK=${CMAKE_CURRENT_BINARY_DIR}/find_package -P ${PROJECT_SOURCE_DIR}/cmake/test_find_package.cmake)
set_tests_properties(find_package_consumer PROPERTIES TIMEOUT 600 RUN_SERIAL TRUE)

# The end-to-end tests of the command write into TMPDIR and must remove what they wrote.
if(TARGET test_polycut_command)
  add_test(NAME polycut_tests_leave_no_outputs
    COMMAND ${CMAKE_COMMAND} -DEXE=$<TARGET_FILE:test_polycut_command>
            -DWORK=${CMAKE_CURRENT_BINARY_DIR}/no_leftover_outputs -P ${PROJECT_SOURCE_DIR}/cmake/test_no_leftover_outputs.cmake)
  set_tests_properties(polycut_tests_leave_no_outputs PROPERTIES TIMEOUT 300)
endif()
# the end-to-end regression script of bench/ (its comparison with a saved summary)
find_package(Python3 COMPONENTS Interpreter QUIET)
if(TARGET polycut AND Python3_Interpreter_FOUND)
  add_test(NAME polycube_regression_script
    COMMAND ${CMAKE_COMMAND} -DPYTHON=${Python3_EXECUTABLE} -DSCRIPT=${PROJECT_SOURCE_DIR}/bench/polycube_regression.py
            -DPOLYCUT=$<TARGET_FILE:polycut> -DWORK=${CMAKE_CURRENT_BINARY_DIR}/regression_script
            -P ${PROJECT_SOURCE_DIR}/cmake/test_polycube_regression_script.cmake)
  set_tests_properties(polycube_regression_script PROPERTIES TIMEOUT 300)
  # the speed benchmark of the exact PolyCube (its verdict against the target)
  add_test(NAME polycube_timing_script
    COMMAND ${CMAKE_COMMAND} -DPYTHON=${Python3_EXECUTABLE} -DSCRIPT=${PROJECT_SOURCE_DIR}/bench/polycube_timing.py
            -DPOLYCUT=$<TARGET_FILE:polycut> -DWORK=${CMAKE_CURRENT_BINARY_DIR}/timing_script
            -P ${PROJECT_SOURCE_DIR}/cmake/test_polycube_timing_script.cmake)
  set_tests_properties(polycube_timing_script PROPERTIES TIMEOUT 300)
elseif(TARGET polycut)
  message(STATUS "No Python 3 interpreter: the tests of bench/polycube_regression.py and bench/polycube_timing.py are not added")
endif()

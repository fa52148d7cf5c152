# ctest script: runs one end-to-end test of test_polycut_command (EXE) with TMPDIR set to an empty
# folder (WORK), and fails when that test process leaves its outputs behind.
file(REMOVE_RECURSE "${WORK}")
file(MAKE_DIRECTORY "${WORK}")
set(ENV{TMPDIR} "${WORK}")
unset(ENV{POLYCUT_KEEP_TEST_OUTPUT})
execute_process(COMMAND "${EXE}" "--gtest_filter=PolycutCommand.GraphcutStageStopsBeforeCornerSplitting"
                RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "the test failed (${rc}):\n${out}\n${err}")
endif()
if(NOT out MATCHES "1 test")
  message(FATAL_ERROR "the test did not run:\n${out}")
endif()
file(GLOB left "${WORK}/*")
if(left)
  message(FATAL_ERROR "the test left outputs in TMPDIR: ${left}")
endif()

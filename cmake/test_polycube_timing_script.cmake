# ctest script: bench/polycube_timing.py (SCRIPT, run by PYTHON) on a unit box written into WORK,
# with the polycut binary POLYCUT: its doctests, a run within a generous target (status 0, "met"),
# the same run against a target of 0 s (status 1, "NOT met"), and a failing polycut run (status 1).
file(REMOVE_RECURSE "${WORK}")
file(MAKE_DIRECTORY "${WORK}/meshes")
file(WRITE "${WORK}/meshes/box.off" "OFF\n8 12 0\n0 0 0\n1 0 0\n1 1 0\n0 1 0\n0 0 1\n1 0 1\n1 1 1\n0 1 1\n"
     "3 0 2 1\n3 0 3 2\n3 4 5 6\n3 4 6 7\n3 0 1 5\n3 0 5 4\n3 1 2 6\n3 1 6 5\n3 2 3 7\n3 2 7 6\n3 3 0 4\n3 3 4 7\n")

function(run_script expected_rc expected_output)
  execute_process(COMMAND "${PYTHON}" "${SCRIPT}" "${POLYCUT}" "${WORK}/out" --mesh box --mesh-dir "${WORK}/meshes" ${ARGN}
                  RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
  if(NOT rc EQUAL expected_rc OR NOT "${out}${err}" MATCHES "${expected_output}")
    message(FATAL_ERROR "${ARGN}: exit status ${rc} (expected ${expected_rc}), output expected to match '${expected_output}':\n${out}\n${err}")
  endif()
endfunction()

execute_process(COMMAND "${PYTHON}" -m doctest "${SCRIPT}" RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "the doctests of ${SCRIPT} failed:\n${out}\n${err}")
endif()
run_script(0 "\\| 1 \\| 12 \\| [0-9]+ \\|.*\\| 0 / 0 \\|.*median [0-9.]+ s, target 1000.0 s: met" --runs 2 --target 1000)
run_script(1 "target 0.0 s: NOT met" --runs 1 --target 0)
run_script(1 "run 0 failed \\(exit status 2\\)" --runs 1 -- --tetgen-switches bogus)

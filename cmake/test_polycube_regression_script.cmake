# ctest script: bench/polycube_regression.py (SCRIPT, run by PYTHON) on a unit box written into WORK,
# with the polycut binary POLYCUT: its doctests and those of bench_args.py (the verdicts against a
# baseline, the extra arguments), a run saved as a
# summary, the same run against that summary (status 0, "same"), and a failing run against it
# (status 1, "FAILED").
file(REMOVE_RECURSE "${WORK}")
file(MAKE_DIRECTORY "${WORK}/meshes")
file(WRITE "${WORK}/meshes/box.off" "OFF\n8 12 0\n0 0 0\n1 0 0\n1 1 0\n0 1 0\n0 0 1\n1 0 1\n1 1 1\n0 1 1\n"
     "3 0 2 1\n3 0 3 2\n3 4 5 6\n3 4 6 7\n3 0 1 5\n3 0 5 4\n3 1 2 6\n3 1 6 5\n3 2 3 7\n3 2 7 6\n3 3 0 4\n3 3 4 7\n")

function(run_script expected_rc expected_output)
  execute_process(COMMAND "${PYTHON}" "${SCRIPT}" "${POLYCUT}" "${WORK}/out" --meshes box --mesh-dir "${WORK}/meshes" ${ARGN}
                  RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
  if(NOT rc EQUAL expected_rc OR NOT out MATCHES "${expected_output}")
    message(FATAL_ERROR "${ARGN}: exit status ${rc} (expected ${expected_rc}), output expected to match '${expected_output}':\n${out}\n${err}")
  endif()
endfunction()

get_filename_component(bench_dir "${SCRIPT}" DIRECTORY)
foreach(module "${SCRIPT}" "${bench_dir}/bench_args.py")
  execute_process(COMMAND "${PYTHON}" -m doctest "${module}" RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "the doctests of ${module} failed:\n${out}\n${err}")
  endif()
endforeach()
run_script(0 "\\| box \\| 12 \\| [0-9]+ \\| \\*\\*0 / 0\\*\\*.*clean: 1 / 1" --save "${WORK}/summary.json")
if(NOT EXISTS "${WORK}/summary.json")
  message(FATAL_ERROR "--save wrote no summary")
endif()
run_script(0 "\\| same \\|.*regressions against the baseline: 0" --baseline "${WORK}/summary.json")
run_script(1 "FAILED: exit status 2.*regressions against the baseline: 1" --baseline "${WORK}/summary.json" -- --tetgen-switches bogus)

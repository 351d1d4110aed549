# Run by ctest: check_includes.cmake must fail on the arrows it is there to refuse (a check that
# cannot fail checks nothing). Copies include/ to WORK, puts one wrong include into the copy at a
# time, and requires the check to fail naming it; the unchanged copy must pass.
# Variables: SOURCE (the source dir), WORK (a scratch dir).
set(check ${SOURCE}/tests/check_includes.cmake)

function(run_check dir out_rc out_text)
  execute_process(COMMAND ${CMAKE_COMMAND} -DSOURCE=${dir} -P ${check} RESULT_VARIABLE rc OUTPUT_VARIABLE o
                  ERROR_VARIABLE e)
  set(${out_rc} ${rc} PARENT_SCOPE)
  set(${out_text} "${o}${e}" PARENT_SCOPE)
endfunction()

# case name; header to change (under include/); the line appended to it; a regex the message must match
set(cases
    "params_includes_stepper|ricimaf/params.hpp|#include \"ricimaf/stepper.hpp\"|params.hpp \\(core\\) reaches ricimaf/stepper.hpp"
    "params_reaches_stepper|ricimaf/validation.hpp|#include \"ricimaf/drive_params.hpp\"|params.hpp \\(core\\) reaches ricimaf/stepper.hpp"
    "core_cycle|ricimaf/layout.hpp|#include \"ricimaf/loads.hpp\"|layout.hpp \\(core\\) reaches itself through its includes.*through ricimaf/loads.hpp"
    "core_includes_run|ricimaf/kinematics.hpp|#include \"ricimaf/run/recorder.hpp\"|kinematics.hpp \\(core\\) includes ricimaf/run/recorder.hpp")

file(REMOVE_RECURSE ${WORK})
file(COPY ${SOURCE}/include DESTINATION ${WORK}/clean)
run_check(${WORK}/clean rc text)
if(NOT rc EQUAL 0)
  message(FATAL_ERROR "the unchanged tree fails the include check:\n${text}")
endif()
foreach(c ${cases})
  string(REPLACE "|" ";" parts "${c}")
  list(GET parts 0 name)
  list(GET parts 1 header)
  list(GET parts 2 line)
  list(GET parts 3 expected)
  file(COPY ${SOURCE}/include DESTINATION ${WORK}/${name})
  file(APPEND ${WORK}/${name}/include/${header} "\n${line}\n")
  run_check(${WORK}/${name} rc text)
  if(rc EQUAL 0)
    message(FATAL_ERROR "${name}: the include check passed with '${line}' in ${header}")
  endif()
  if(NOT text MATCHES "${expected}")
    message(FATAL_ERROR "${name}: the include check failed without saying /${expected}/:\n${text}")
  endif()
  message(STATUS "${name}: refused as expected")
endforeach()
file(REMOVE_RECURSE ${WORK})

# Run by ctest: installs ricimaf from the build tree into a scratch prefix, then builds and runs
# the consumer project twice: through find_package(ricimaf CONFIG) and through add_subdirectory.
# Variables: SOURCE (ricimaf source dir), BUILD (its build dir), WORK (scratch dir).
file(REMOVE_RECURSE ${WORK})
file(MAKE_DIRECTORY ${WORK})
function(run)
  execute_process(COMMAND ${ARGV} RESULT_VARIABLE rc OUTPUT_VARIABLE out ERROR_VARIABLE err)
  if(NOT rc EQUAL 0)
    message(FATAL_ERROR "failed (${rc}): ${ARGV}\n${out}\n${err}")
  endif()
endfunction()
run(${CMAKE_COMMAND} --install ${BUILD} --prefix ${WORK}/prefix)
foreach(mode package subdirectory)
  run(${CMAKE_COMMAND} -S ${SOURCE}/tests/packaging/consumer -B ${WORK}/${mode}
      -DRICIMAF_CONSUME=${mode} -DRICIMAF_SOURCE=${SOURCE} -DCMAKE_PREFIX_PATH=${WORK}/prefix
      # as a subproject ricimaf must configure without CLI11 (its CLI, tests and install rules
      # default to off below the top level): hide CLI11 from both modes
      -DCMAKE_DISABLE_FIND_PACKAGE_CLI11=TRUE)
  run(${CMAKE_COMMAND} --build ${WORK}/${mode})
  run(${WORK}/${mode}/consumer)
  message(STATUS "consumer via ${mode}: ok")
endforeach()

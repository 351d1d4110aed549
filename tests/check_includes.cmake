# Run by ctest: the include graph of include/ricimaf/ (README "What is in it"; STYLE.md: nothing
# includes upwards). Each layer may include only the layers below it:
#   core      include/ricimaf/*.hpp,       ricimaf/*.hpp and ricimaf/tracking/ (core), Eigen, the
#             include/ricimaf/tracking/    standard library
#   run       include/ricimaf/run/         core, run/
#   ida       include/ricimaf/ida/         core, ida/, SUNDIALS
#   io        include/ricimaf/io/          core, run/, io/, yaml-cpp
#   commands  include/ricimaf/commands/    core, run/, ida/, commands/
# Variable: SOURCE (the source dir). "core" below stands for both core folders.
set(allowed_core "^ricimaf/[a-z_]+\\.hpp$|^ricimaf/tracking/|^Eigen/|^[a-z_]+$")
set(allowed_run "^ricimaf/[a-z_]+\\.hpp$|^ricimaf/tracking/|^ricimaf/run/|^[a-z_]+$")
set(allowed_ida "^ricimaf/[a-z_]+\\.hpp$|^ricimaf/tracking/|^ricimaf/ida/|^Eigen/|^[a-z_]+$|^ida/|^nvector/|^sundials/|^sunlinsol/|^sunmatrix/")
set(allowed_io "^ricimaf/[a-z_]+\\.hpp$|^ricimaf/tracking/|^ricimaf/run/|^ricimaf/io/|^yaml-cpp/|^[a-z_]+$")
set(allowed_commands "^ricimaf/[a-z_]+\\.hpp$|^ricimaf/tracking/|^ricimaf/run/|^ricimaf/ida/|^ricimaf/commands/|^[a-z_]+$")
set(failures "")
set(checked 0)
foreach(layer core run ida io commands)
  if(layer STREQUAL "core")
    file(GLOB headers ${SOURCE}/include/ricimaf/*.hpp ${SOURCE}/include/ricimaf/tracking/*.hpp)
  else()
    file(GLOB headers ${SOURCE}/include/ricimaf/${layer}/*.hpp)
  endif()
  foreach(h ${headers})
    file(STRINGS ${h} lines REGEX "^[ \t]*#[ \t]*include")
    foreach(line ${lines})
      string(REGEX REPLACE "^[ \t]*#[ \t]*include[ \t]*[<\"]([^>\"]+)[>\"].*$" "\\1" inc "${line}")
      math(EXPR checked "${checked} + 1")
      if(NOT inc MATCHES "${allowed_${layer}}")
        file(RELATIVE_PATH rel ${SOURCE} ${h})
        string(APPEND failures "  ${rel} (${layer}) includes ${inc}\n")
      endif()
    endforeach()
  endforeach()
endforeach()
if(failures)
  message(FATAL_ERROR "includes against the layering:\n${failures}")
endif()
if(checked LESS 50)
  message(FATAL_ERROR "only ${checked} includes found: the check is not reading the headers")
endif()
message(STATUS "${checked} includes checked: the layers include only what is below them")

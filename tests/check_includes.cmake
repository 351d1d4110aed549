# Run by ctest: the include graph of include/ricimaf/ (README "What is in it"; STYLE.md: nothing
# includes upwards). Each layer may include only the layers below it:
#   core      include/ricimaf/*.hpp,       ricimaf/*.hpp and ricimaf/tracking/ (core), Eigen, the
#             include/ricimaf/tracking/    standard library
#   run       include/ricimaf/run/         core, run/
#   ida       include/ricimaf/ida/         core, ida/, SUNDIALS
#   io        include/ricimaf/io/          core, run/, io/, yaml-cpp
#   commands  include/ricimaf/commands/    core, run/, ida/, commands/
# Within the core, no header includes one above it: the graph of the core's own includes has no
# cycle (a header never reaches itself through its includes; a cycle is the one way an include can
# point up), and params.hpp (the robot's parameters, at the bottom) does not reach stepper.hpp
# (the motors hold the robot's drive parameters beside it, drive_params.hpp, not inside it).
# Variable: SOURCE (the source dir). "core" below stands for both core folders.
cmake_policy(SET CMP0057 NEW) # if(... IN_LIST ...)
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
    if(layer STREQUAL "core")
      file(RELATIVE_PATH from ${SOURCE}/include ${h})
      string(MAKE_C_IDENTIFIER "${from}" from_id)
      list(APPEND core_headers ${from})
    endif()
    file(STRINGS ${h} lines REGEX "^[ \t]*#[ \t]*include")
    foreach(line ${lines})
      string(REGEX REPLACE "^[ \t]*#[ \t]*include[ \t]*[<\"]([^>\"]+)[>\"].*$" "\\1" inc "${line}")
      math(EXPR checked "${checked} + 1")
      if(layer STREQUAL "core" AND inc MATCHES "^ricimaf/")
        list(APPEND core_deps_${from_id} ${inc})
      endif()
      if(NOT inc MATCHES "${allowed_${layer}}")
        file(RELATIVE_PATH rel ${SOURCE} ${h})
        string(APPEND failures "  ${rel} (${layer}) includes ${inc}\n")
      endif()
    endforeach()
  endforeach()
endforeach()
# Everything each core header reaches through its includes (the closure of core_deps_*), then
# the headers that reach themselves.
foreach(h ${core_headers})
  string(MAKE_C_IDENTIFIER "${h}" id)
  set(reach ${core_deps_${id}})
  set(queue ${reach})
  while(queue)
    list(POP_FRONT queue next)
    string(MAKE_C_IDENTIFIER "${next}" next_id)
    foreach(d ${core_deps_${next_id}})
      if(NOT d IN_LIST reach)
        list(APPEND reach ${d})
        list(APPEND queue ${d})
      endif()
    endforeach()
  endwhile()
  set(reach_${id} ${reach})
endforeach()
foreach(h ${core_headers})
  string(MAKE_C_IDENTIFIER "${h}" id)
  if(h IN_LIST reach_${id})
    set(via "")
    foreach(d ${core_deps_${id}})
      string(MAKE_C_IDENTIFIER "${d}" d_id)
      if(d STREQUAL h OR h IN_LIST reach_${d_id})
        list(APPEND via ${d})
      endif()
    endforeach()
    string(REPLACE ";" ", " via "${via}")
    string(APPEND failures "  include/${h} (core) reaches itself through its includes (a cycle, an arrow back "
                           "up): through ${via}\n")
  endif()
endforeach()
if(NOT "ricimaf/params.hpp" IN_LIST core_headers OR NOT "ricimaf/stepper.hpp" IN_LIST core_headers)
  string(APPEND failures "  include/ricimaf/params.hpp or stepper.hpp not found: the check is not reading them\n")
elseif("ricimaf/stepper.hpp" IN_LIST reach_ricimaf_params_hpp)
  string(APPEND failures "  include/ricimaf/params.hpp (core) reaches ricimaf/stepper.hpp through its includes: the "
                         "robot's parameters sit below the motors' (drive_params.hpp holds both)\n")
endif()

if(failures)
  message(FATAL_ERROR "includes against the layering:\n${failures}")
endif()
if(checked LESS 50)
  message(FATAL_ERROR "only ${checked} includes found: the check is not reading the headers")
endif()
message(STATUS "${checked} includes checked: the layers include only what is below them")

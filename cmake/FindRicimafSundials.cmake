# Locates SUNDIALS IDA, 6.x or 7.x (Debian 12: libsundials-dev 6.4, the default; a SUNDIALS 7 install
# given by -DSUNDIALS_DIR=<prefix>/lib/cmake/sundials or CMAKE_PREFIX_PATH), and defines the imported
# target ricimaf::sundials_ida: IDA, the serial N_Vector, the dense matrix and the dense linear solver
# (and, in 7.x, sundials_core, through SUNDIALS' own targets). Uses SUNDIALS' own package config when it
# is there, else finds the libraries directly. Sets RICIMAF_SUNDIALS_VERSION (e.g. 6.4.1).
#
# The velocity projection of ricimaf::ida needs IDA's internal header ida/ida_impl.h
# (include/ricimaf/ida/sundials.hpp). Debian installs it; a SUNDIALS 7 install does not: give the
# source tree it was built from as -DRICIMAF_SUNDIALS_SOURCE_DIR=<dir> (its src/ida and src/sundials go
# on the include path, after a check that its version is the installed one). Without it the commands
# run the plain DAE with Baumgarte damping and say so.
if(TARGET ricimaf::sundials_ida)
  set(RICIMAF_SUNDIALS_FOUND TRUE)
  return()
endif()
set(RICIMAF_SUNDIALS_FOUND FALSE)
set(RICIMAF_SUNDIALS_SOURCE_DIR "" CACHE PATH
    "SUNDIALS source tree of the installed version, for ida_impl.h where the install lacks it (SUNDIALS 7)")

find_package(SUNDIALS 6.0 CONFIG QUIET)
if(SUNDIALS_FOUND AND SUNDIALS_VERSION VERSION_GREATER_EQUAL 8)
  message(STATUS "SUNDIALS ${SUNDIALS_VERSION} in ${SUNDIALS_DIR}: ricimaf::ida supports 6.x and 7.x")
  set(SUNDIALS_FOUND FALSE)
endif()
if(SUNDIALS_FOUND AND TARGET SUNDIALS::ida_shared)
  add_library(ricimaf::sundials_ida INTERFACE IMPORTED)
  set_target_properties(ricimaf::sundials_ida PROPERTIES INTERFACE_LINK_LIBRARIES
    "SUNDIALS::ida_shared;SUNDIALS::sunlinsoldense_shared;SUNDIALS::sunmatrixdense_shared;SUNDIALS::nvecserial_shared")
  set(RICIMAF_SUNDIALS_FOUND TRUE)
  set(_ricimaf_sundials_version "${SUNDIALS_VERSION}")
else()
  find_path(RICIMAF_SUNDIALS_INCLUDE_DIR ida/ida.h)
  find_library(RICIMAF_SUNDIALS_IDA sundials_ida)
  find_library(RICIMAF_SUNDIALS_NVEC sundials_nvecserial)
  find_library(RICIMAF_SUNDIALS_MAT sundials_sunmatrixdense)
  find_library(RICIMAF_SUNDIALS_LS sundials_sunlinsoldense)
  find_library(RICIMAF_SUNDIALS_CORE sundials_core) # 7.x only
  if(RICIMAF_SUNDIALS_INCLUDE_DIR AND RICIMAF_SUNDIALS_IDA AND RICIMAF_SUNDIALS_NVEC
     AND RICIMAF_SUNDIALS_MAT AND RICIMAF_SUNDIALS_LS)
    file(STRINGS "${RICIMAF_SUNDIALS_INCLUDE_DIR}/sundials/sundials_config.h" _ricimaf_v
         REGEX "^#define SUNDIALS_VERSION \"")
    string(REGEX REPLACE ".*\"(.*)\".*" "\\1" _ricimaf_sundials_version "${_ricimaf_v}")
    set(_ricimaf_libs "${RICIMAF_SUNDIALS_IDA};${RICIMAF_SUNDIALS_LS};${RICIMAF_SUNDIALS_MAT};${RICIMAF_SUNDIALS_NVEC}")
    if(_ricimaf_sundials_version VERSION_GREATER_EQUAL 7 AND RICIMAF_SUNDIALS_CORE)
      list(APPEND _ricimaf_libs "${RICIMAF_SUNDIALS_CORE}")
    endif()
    if(_ricimaf_sundials_version VERSION_GREATER_EQUAL 6 AND _ricimaf_sundials_version VERSION_LESS 8)
      add_library(ricimaf::sundials_ida INTERFACE IMPORTED)
      set_target_properties(ricimaf::sundials_ida PROPERTIES
        INTERFACE_INCLUDE_DIRECTORIES "${RICIMAF_SUNDIALS_INCLUDE_DIR}"
        INTERFACE_LINK_LIBRARIES "${_ricimaf_libs}")
      set(RICIMAF_SUNDIALS_FOUND TRUE)
    endif()
  endif()
endif()

if(NOT RICIMAF_SUNDIALS_FOUND)
  message(STATUS "SUNDIALS IDA 6.x or 7.x not found: ricimaf::ida and ricimaf-sim are not built")
  return()
endif()
set(RICIMAF_SUNDIALS_VERSION "${_ricimaf_sundials_version}" CACHE INTERNAL "the SUNDIALS version found")

if(RICIMAF_SUNDIALS_SOURCE_DIR)
  set(_ricimaf_src "${RICIMAF_SUNDIALS_SOURCE_DIR}")
  set(_ricimaf_src_version "")
  if(EXISTS "${_ricimaf_src}/CMakeLists.txt" AND EXISTS "${_ricimaf_src}/src/ida/ida_impl.h")
    file(STRINGS "${_ricimaf_src}/CMakeLists.txt" _ricimaf_parts REGEX "^set\\(PACKAGE_VERSION_(MAJOR|MINOR|PATCH) ")
    foreach(_part MAJOR MINOR PATCH)
      string(REGEX MATCH "PACKAGE_VERSION_${_part} \"([0-9]+)\"" _m "${_ricimaf_parts}")
      list(APPEND _ricimaf_src_version "${CMAKE_MATCH_1}")
    endforeach()
    string(REPLACE ";" "." _ricimaf_src_version "${_ricimaf_src_version}")
  endif()
  if(_ricimaf_src_version STREQUAL RICIMAF_SUNDIALS_VERSION)
    set_property(TARGET ricimaf::sundials_ida APPEND PROPERTY INTERFACE_INCLUDE_DIRECTORIES
      "${_ricimaf_src}/src;${_ricimaf_src}/src/sundials")
    # sundials.hpp uses ida/ida_impl.h of a 7.x only when this says it is the version's own
    string(REPLACE "." ";" _ricimaf_vl "${_ricimaf_src_version}")
    list(GET _ricimaf_vl 0 _ma)
    list(GET _ricimaf_vl 1 _mi)
    list(GET _ricimaf_vl 2 _pa)
    math(EXPR _ricimaf_vn "${_ma} * 10000 + ${_mi} * 100 + ${_pa}")
    set_property(TARGET ricimaf::sundials_ida APPEND PROPERTY INTERFACE_COMPILE_DEFINITIONS
      "RICIMAF_SUNDIALS_IMPL_VERSION=${_ricimaf_vn}")
    message(STATUS "ricimaf: IDA's internal header from ${_ricimaf_src}/src/ida (SUNDIALS ${_ricimaf_src_version})")
  else()
    message(WARNING "RICIMAF_SUNDIALS_SOURCE_DIR=${_ricimaf_src} is not the source of SUNDIALS "
            "${RICIMAF_SUNDIALS_VERSION} (found '${_ricimaf_src_version}'): not used; no velocity projection")
  endif()
endif()
message(STATUS "ricimaf: SUNDIALS ${RICIMAF_SUNDIALS_VERSION}")

# Locates SUNDIALS IDA (Debian 12: libsundials-dev 6.4) and defines the imported target
# ricimaf::sundials_ida: IDA, the serial N_Vector, the dense matrix and the dense linear solver.
# Uses SUNDIALS' own package config when it is there, else finds the libraries directly.
if(TARGET ricimaf::sundials_ida)
  set(RICIMAF_SUNDIALS_FOUND TRUE)
  return()
endif()
set(RICIMAF_SUNDIALS_FOUND FALSE)
find_package(SUNDIALS 6.0 CONFIG QUIET)
if(SUNDIALS_FOUND AND TARGET SUNDIALS::ida_shared)
  add_library(ricimaf::sundials_ida INTERFACE IMPORTED)
  set_target_properties(ricimaf::sundials_ida PROPERTIES INTERFACE_LINK_LIBRARIES
    "SUNDIALS::ida_shared;SUNDIALS::sunlinsoldense_shared;SUNDIALS::sunmatrixdense_shared;SUNDIALS::nvecserial_shared")
  set(RICIMAF_SUNDIALS_FOUND TRUE)
  return()
endif()
find_path(RICIMAF_SUNDIALS_INCLUDE_DIR ida/ida.h)
find_library(RICIMAF_SUNDIALS_IDA sundials_ida)
find_library(RICIMAF_SUNDIALS_NVEC sundials_nvecserial)
find_library(RICIMAF_SUNDIALS_MAT sundials_sunmatrixdense)
find_library(RICIMAF_SUNDIALS_LS sundials_sunlinsoldense)
if(RICIMAF_SUNDIALS_INCLUDE_DIR AND RICIMAF_SUNDIALS_IDA AND RICIMAF_SUNDIALS_NVEC
   AND RICIMAF_SUNDIALS_MAT AND RICIMAF_SUNDIALS_LS)
  add_library(ricimaf::sundials_ida INTERFACE IMPORTED)
  set_target_properties(ricimaf::sundials_ida PROPERTIES
    INTERFACE_INCLUDE_DIRECTORIES "${RICIMAF_SUNDIALS_INCLUDE_DIR}"
    INTERFACE_LINK_LIBRARIES "${RICIMAF_SUNDIALS_IDA};${RICIMAF_SUNDIALS_LS};${RICIMAF_SUNDIALS_MAT};${RICIMAF_SUNDIALS_NVEC}")
  set(RICIMAF_SUNDIALS_FOUND TRUE)
else()
  message(STATUS "SUNDIALS IDA not found: ricimaf::ida and ricimaf-sim are not built")
endif()

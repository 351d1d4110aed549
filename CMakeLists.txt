cmake_minimum_required(VERSION 3.16)
project(ricimaf VERSION 0.1.0 LANGUAGES CXX
        DESCRIPTION "Kinematics and constrained dynamics of the RICIMAF differential-drive robot")

set(RICIMAF_TOP_LEVEL OFF)
if(CMAKE_SOURCE_DIR STREQUAL PROJECT_SOURCE_DIR)
  set(RICIMAF_TOP_LEVEL ON)
endif()

# What `pip install .` sets (pyproject.toml): the Python module and its install rules only.
option(RICIMAF_PYTHON_ONLY "Build only the Python module ricimaf._core (no tests, examples, benchmarks, CLI)" OFF)
set(RICIMAF_DEFAULT_ON ${RICIMAF_TOP_LEVEL})
if(RICIMAF_PYTHON_ONLY)
  set(RICIMAF_DEFAULT_ON OFF)
endif()
option(RICIMAF_BUILD_TESTS "Build the tests (default: only when ricimaf is the top-level project)" ${RICIMAF_DEFAULT_ON})
option(RICIMAF_BUILD_EXAMPLES "Build the examples" ${RICIMAF_DEFAULT_ON})
option(RICIMAF_BUILD_BENCH "Build the benchmarks" ${RICIMAF_DEFAULT_ON})
option(RICIMAF_BUILD_CLI "Build ricimaf-sim (needs SUNDIALS, yaml-cpp, CLI11; default: only at top level)" ${RICIMAF_DEFAULT_ON})
option(RICIMAF_INSTALL "Generate the install rules (default: only at top level)" ${RICIMAF_DEFAULT_ON})
option(RICIMAF_WERROR "Treat warnings in the project's own code as errors" OFF)
option(RICIMAF_FUZZ "Build the libFuzzer targets of fuzz/ (needs clang; scripts/fuzz.sh)" OFF)

if(RICIMAF_TOP_LEVEL)
  set(CMAKE_CXX_STANDARD 17)
  set(CMAKE_CXX_STANDARD_REQUIRED ON)
  set(CMAKE_CXX_EXTENSIONS OFF)
  if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
    set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
  endif()
endif()

include(GNUInstallDirs)
include(CMakePackageConfigHelpers)

find_package(Eigen3 3.3 REQUIRED NO_MODULE)

# --- ricimaf::core: Eigen only, header-only -------------------------------------------------
add_library(ricimaf_core INTERFACE)
add_library(ricimaf::core ALIAS ricimaf_core)
set_target_properties(ricimaf_core PROPERTIES EXPORT_NAME core)
target_include_directories(ricimaf_core INTERFACE
  $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
target_link_libraries(ricimaf_core INTERFACE Eigen3::Eigen)
target_compile_features(ricimaf_core INTERFACE cxx_std_17)
set(RICIMAF_EXPORT_TARGETS ricimaf_core)

# --- ricimaf::run: the host layer (run loop, column recorder, summary, plain inputs) ----------
add_library(ricimaf_run INTERFACE)
add_library(ricimaf::run ALIAS ricimaf_run)
set_target_properties(ricimaf_run PROPERTIES EXPORT_NAME run)
target_link_libraries(ricimaf_run INTERFACE ricimaf_core)
list(APPEND RICIMAF_EXPORT_TARGETS ricimaf_run)

# --- ricimaf::io (yaml-cpp) and ricimaf::ida (SUNDIALS IDA) beside the core -----------------
find_package(yaml-cpp QUIET)
include(cmake/FindRicimafSundials.cmake)

if(yaml-cpp_FOUND)
  add_library(ricimaf_io INTERFACE)
  add_library(ricimaf::io ALIAS ricimaf_io)
  set_target_properties(ricimaf_io PROPERTIES EXPORT_NAME io)
  target_link_libraries(ricimaf_io INTERFACE ricimaf_run yaml-cpp)
  list(APPEND RICIMAF_EXPORT_TARGETS ricimaf_io)
endif()

if(RICIMAF_SUNDIALS_FOUND)
  add_library(ricimaf_ida INTERFACE)
  add_library(ricimaf::ida ALIAS ricimaf_ida)
  set_target_properties(ricimaf_ida PROPERTIES EXPORT_NAME ida)
  target_link_libraries(ricimaf_ida INTERFACE ricimaf_core ricimaf::sundials_ida)
  list(APPEND RICIMAF_EXPORT_TARGETS ricimaf_ida)
  # --- ricimaf::commands: simulate, inverse, ... as library functions (run + ida) -----------
  add_library(ricimaf_commands INTERFACE)
  add_library(ricimaf::commands ALIAS ricimaf_commands)
  set_target_properties(ricimaf_commands PROPERTIES EXPORT_NAME commands)
  target_link_libraries(ricimaf_commands INTERFACE ricimaf_run ricimaf_ida)
  list(APPEND RICIMAF_EXPORT_TARGETS ricimaf_commands)
endif()

# Warnings for the project's own targets only.
add_library(ricimaf_warnings INTERFACE)
target_compile_options(ricimaf_warnings INTERFACE -Wall -Wextra -Wpedantic $<$<BOOL:${RICIMAF_WERROR}>:-Werror>)

if(RICIMAF_BUILD_CLI AND TARGET ricimaf_io AND TARGET ricimaf_ida AND EXISTS ${PROJECT_SOURCE_DIR}/src/cli/CMakeLists.txt)
  find_package(CLI11 CONFIG REQUIRED)
  add_subdirectory(src/cli)
endif()

# The tests need Catch2, which the simulator's own setup (the README's first command,
# scripts/setup.sh without --all) does not install: without it the tests are left out, said once.
if(RICIMAF_BUILD_TESTS)
  find_package(Catch2 2 QUIET)
  if(NOT Catch2_FOUND)
    message(STATUS "ricimaf: Catch2 not found, the tests are not built (scripts/setup.sh --all installs it)")
    set(RICIMAF_BUILD_TESTS OFF)
  endif()
endif()
if(RICIMAF_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
if(RICIMAF_FUZZ)
  add_subdirectory(fuzz)
endif()
if(RICIMAF_BUILD_EXAMPLES AND EXISTS ${PROJECT_SOURCE_DIR}/examples/CMakeLists.txt)
  add_subdirectory(examples)
endif()
if(RICIMAF_BUILD_BENCH AND EXISTS ${PROJECT_SOURCE_DIR}/bench/CMakeLists.txt)
  add_subdirectory(bench)
endif()

# --- the Python module ricimaf._core (python/): pybind11 + Python 3 (+ NumPy to run it) -------
# Debian's /usr/bin/python3 unless the caller names an interpreter (scikit-build-core passes its own),
# so that the module matches the interpreter that has python3-numpy and runs the tests.
set(RICIMAF_PYTHON_DEFAULT OFF)
if((RICIMAF_TOP_LEVEL OR RICIMAF_PYTHON_ONLY) AND TARGET ricimaf_commands AND TARGET ricimaf_io)
  if(NOT DEFINED Python3_EXECUTABLE AND NOT SKBUILD AND EXISTS /usr/bin/python3)
    set(Python3_EXECUTABLE /usr/bin/python3)
  endif()
  find_package(Python3 3.8 QUIET COMPONENTS Interpreter Development.Module OPTIONAL_COMPONENTS NumPy)
  if(Python3_FOUND AND SKBUILD)
    # `pip install .`: the pybind11 of the build environment (pyproject.toml: >= 2.12, which reads
    # NumPy 1.x and 2.x), not Debian's 2.10
    execute_process(COMMAND ${Python3_EXECUTABLE} -c "import pybind11; print(pybind11.get_cmake_dir())"
                    OUTPUT_VARIABLE _ricimaf_pybind11_dir OUTPUT_STRIP_TRAILING_WHITESPACE ERROR_QUIET)
    find_package(pybind11 2.12 CONFIG REQUIRED HINTS ${_ricimaf_pybind11_dir})
  elseif(Python3_FOUND)
    find_package(pybind11 2.6 CONFIG QUIET)
  endif()
  # NumPy is needed to run the module, not to build it (pybind11 finds it at run time): a
  # `pip install .` build environment does not have it.
  if(Python3_FOUND AND pybind11_FOUND AND (Python3_NumPy_FOUND OR SKBUILD))
    set(RICIMAF_PYTHON_DEFAULT ON)
  endif()
  # A sanitizer-instrumented module cannot be loaded into an uninstrumented python3.
  if(CMAKE_CXX_FLAGS MATCHES "-fsanitize" AND NOT RICIMAF_PYTHON_ONLY)
    set(RICIMAF_PYTHON_DEFAULT OFF)
  endif()
endif()
option(RICIMAF_BUILD_PYTHON "Build the Python module (default: when pybind11, Python 3 and NumPy are found)"
       ${RICIMAF_PYTHON_DEFAULT})
if(RICIMAF_BUILD_PYTHON)
  add_subdirectory(python)
else()
  message(STATUS "ricimaf: Python module not built (RICIMAF_BUILD_PYTHON is OFF)")
endif()

set(RICIMAF_HAVE_IO 0)
set(RICIMAF_HAVE_IDA 0)
if(TARGET ricimaf_io)
  set(RICIMAF_HAVE_IO 1)
endif()
if(TARGET ricimaf_ida)
  set(RICIMAF_HAVE_IDA 1)
endif()

# --- install and export ----------------------------------------------------------------------
if(RICIMAF_INSTALL)
install(DIRECTORY include/ricimaf DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(TARGETS ${RICIMAF_EXPORT_TARGETS} EXPORT ricimafTargets)
install(EXPORT ricimafTargets NAMESPACE ricimaf:: DESTINATION ${CMAKE_INSTALL_DATADIR}/ricimaf/cmake)
configure_package_config_file(cmake/ricimafConfig.cmake.in
  ${PROJECT_BINARY_DIR}/ricimafConfig.cmake
  INSTALL_DESTINATION ${CMAKE_INSTALL_DATADIR}/ricimaf/cmake)
write_basic_package_version_file(${PROJECT_BINARY_DIR}/ricimafConfigVersion.cmake
  COMPATIBILITY SameMinorVersion ARCH_INDEPENDENT)
install(FILES ${PROJECT_BINARY_DIR}/ricimafConfig.cmake ${PROJECT_BINARY_DIR}/ricimafConfigVersion.cmake
  cmake/FindRicimafSundials.cmake
  DESTINATION ${CMAKE_INSTALL_DATADIR}/ricimaf/cmake)
install(FILES data/params.yaml DESTINATION ${CMAKE_INSTALL_DATADIR}/ricimaf)
endif()

# --- the API reference (docs/api.md): `cmake --build build --target docs`, Debian's doxygen ----
# Every doxygen warning (an undocumented public member, a \param that names no parameter, a broken
# link) fails the target: WARN_AS_ERROR = FAIL_ON_WARNINGS (all warnings are listed, then it fails).
if(RICIMAF_TOP_LEVEL AND NOT RICIMAF_PYTHON_ONLY)
  find_package(Doxygen 1.9 QUIET)
  if(DOXYGEN_FOUND)
    set(RICIMAF_DOCS_DIR ${PROJECT_BINARY_DIR}/docs)
    configure_file(cmake/Doxyfile.in ${RICIMAF_DOCS_DIR}/Doxyfile @ONLY)
    add_custom_target(docs
      COMMAND Doxygen::doxygen ${RICIMAF_DOCS_DIR}/Doxyfile
      COMMAND ${CMAKE_COMMAND} -E echo "docs: no warnings; the reference is ${RICIMAF_DOCS_DIR}/html/index.html"
      WORKING_DIRECTORY ${RICIMAF_DOCS_DIR}
      COMMENT "doxygen: the API reference of include/ricimaf" VERBATIM)
  else()
    add_custom_target(docs
      COMMAND ${CMAKE_COMMAND} -E echo "docs: doxygen not found (Debian: apt-get install doxygen; scripts/setup.sh --all)"
      COMMAND ${CMAKE_COMMAND} -E false)
  endif()
endif()

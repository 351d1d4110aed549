# ricimaf._core: the pybind11 module under the Python package ricimaf (python/ricimaf/). Built
# by the top-level CMakeLists when pybind11 and Python 3 are found (RICIMAF_BUILD_PYTHON), and by
# `pip install .` through scikit-build-core (pyproject.toml, RICIMAF_PYTHON_ONLY).
if(NOT Python3_FOUND OR NOT pybind11_FOUND)
  message(FATAL_ERROR "RICIMAF_BUILD_PYTHON needs Python 3 (Development.Module) and pybind11 "
                      "(Debian: python3-dev pybind11-dev; scripts/setup.sh installs them)")
endif()

pybind11_add_module(ricimaf_python MODULE
  src/module.cpp src/params.cpp src/inputs.cpp src/tracking.cpp src/functions.cpp src/runs.cpp src/identify.cpp src/plan.cpp src/export.cpp src/common.hpp)
# The module is ricimaf/_core.<abi>.so in the build tree, beside nothing else: the package's
# Python files stay in the source tree, and ricimaf/__init__.py joins the two (pkgutil.extend_path).
set_target_properties(ricimaf_python PROPERTIES OUTPUT_NAME _core
                      LIBRARY_OUTPUT_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}/ricimaf)
target_link_libraries(ricimaf_python PRIVATE ricimaf::commands ricimaf::io ricimaf_warnings)
target_compile_options(ricimaf_python PRIVATE $<$<CONFIG:Release>:-O3>)

# Where `cmake --install` puts the package: <prefix>/lib/python3.X/site-packages/ricimaf (so
# `--prefix ~/.local` is the user site of that python3), or the wheel's root under scikit-build-core.
if(SKBUILD)
  set(_ricimaf_python_dir ".")
else()
  set(_ricimaf_python_dir "lib/python${Python3_VERSION_MAJOR}.${Python3_VERSION_MINOR}/site-packages")
endif()
set(RICIMAF_PYTHON_INSTALL_DIR "${_ricimaf_python_dir}" CACHE STRING
    "Directory (relative to the install prefix) that receives the Python package ricimaf")
install(TARGETS ricimaf_python LIBRARY DESTINATION ${RICIMAF_PYTHON_INSTALL_DIR}/ricimaf COMPONENT python)
file(GLOB _ricimaf_py_files CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/ricimaf/*.py
     ${CMAKE_CURRENT_SOURCE_DIR}/ricimaf/*.pyi)
install(FILES ${_ricimaf_py_files} ${CMAKE_CURRENT_SOURCE_DIR}/ricimaf/py.typed
        DESTINATION ${RICIMAF_PYTHON_INSTALL_DIR}/ricimaf COMPONENT python)

# ctest: the Python suite with Debian's python3 (pytest, numpy, pandas, distributed), on the module
# of this build and the package sources.
if(RICIMAF_BUILD_TESTS)
  set(_ricimaf_py_env
      "PYTHONPATH=${CMAKE_CURRENT_BINARY_DIR}:${CMAKE_CURRENT_SOURCE_DIR}"
      "RICIMAF_BUILD_DIR=${PROJECT_BINARY_DIR}" "PYTHONDONTWRITEBYTECODE=1")
  if(TARGET ricimaf-sim)
    list(APPEND _ricimaf_py_env "RICIMAF_SIM=$<TARGET_FILE:ricimaf-sim>")
  endif()
  add_test(NAME python
           COMMAND ${Python3_EXECUTABLE} -m pytest -q -p no:cacheprovider ${CMAKE_CURRENT_SOURCE_DIR}/tests
           WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
  set_tests_properties(python PROPERTIES ENVIRONMENT "${_ricimaf_py_env}" TIMEOUT 600)
endif()

# ricimaf-bench: per-call costs and whole-simulation timings (prints figures; not a ctest test).
if(TARGET ricimaf_io AND TARGET ricimaf_ida)
  find_package(CLI11 CONFIG REQUIRED)
  find_package(Threads REQUIRED)
  add_executable(ricimaf-bench bench.cpp csv_bench.hpp)
  target_link_libraries(ricimaf-bench PRIVATE ricimaf::io ricimaf::ida ricimaf::commands CLI11::CLI11 Threads::Threads
                                              ricimaf_warnings)
  target_compile_options(ricimaf-bench PRIVATE $<$<CONFIG:Release>:-O3>)
endif()

# ida-variants: the measurements of docs/ida.md (prints a table; the IDA setups it compares are
# defined in the program, the library has only the default). Uses the reference cases' helpers.
if(TARGET ricimaf_ida)
  add_executable(ida-variants ida_variants.cpp)
  target_link_libraries(ida-variants PRIVATE ricimaf::ida ricimaf_warnings)
  target_include_directories(ida-variants PRIVATE ${PROJECT_SOURCE_DIR}/tests)
  target_compile_definitions(ida-variants PRIVATE RICIMAF_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  target_compile_options(ida-variants PRIVATE $<$<CONFIG:Release>:-O3>)
endif()

# ricimaf-bench: per-call costs and whole-simulation timings (prints figures; not a ctest test).
if(TARGET ricimaf_io AND TARGET ricimaf_ida)
  find_package(CLI11 CONFIG REQUIRED)
  add_executable(ricimaf-bench bench.cpp)
  target_link_libraries(ricimaf-bench PRIVATE ricimaf::io ricimaf::ida CLI11::CLI11 ricimaf_warnings)
  target_compile_options(ricimaf-bench PRIVATE $<$<CONFIG:Release>:-O3>)
endif()

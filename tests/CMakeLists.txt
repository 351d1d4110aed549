find_package(Catch2 2 REQUIRED)

add_library(ricimaf_test_main OBJECT test_main.cpp)
target_link_libraries(ricimaf_test_main PUBLIC Catch2::Catch2)

# ricimaf_add_test(name source... [LIBS lib...]): one executable per test file, run by ctest.
function(ricimaf_add_test name)
  cmake_parse_arguments(T "" "" "LIBS" ${ARGN})
  add_executable(${name} ${T_UNPARSED_ARGUMENTS} $<TARGET_OBJECTS:ricimaf_test_main>)
  target_link_libraries(${name} PRIVATE ricimaf::core Catch2::Catch2 ricimaf_warnings ${T_LIBS})
  target_compile_definitions(${name} PRIVATE RICIMAF_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  add_test(NAME ${name} COMMAND ${name})
endfunction()

ricimaf_add_test(test_kinematics test_kinematics.cpp)
ricimaf_add_test(test_constraints test_constraints.cpp)
ricimaf_add_test(test_dynamics test_dynamics.cpp)

# --- YAML loaders and CSV (ricimaf::io) -----------------------------------------------------
if(TARGET ricimaf::io)
  ricimaf_add_test(test_io test_io.cpp LIBS ricimaf::io)
endif()

# ricimaf-sim: the command line (INTERFACE.md). Files, options, terminals and exit codes live
# only here; the libraries below it know none of them.
add_executable(ricimaf-sim main.cpp run_report.hpp)
target_link_libraries(ricimaf-sim PRIVATE ricimaf::io ricimaf::ida CLI11::CLI11 ricimaf_warnings)
install(TARGETS ricimaf-sim RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})

# Examples. examples/firmware is a separate project for the arm-none-eabi toolchain
# (cmake/arm-none-eabi.cmake) and is not built from here.

# Scenario and motion files for ricimaf-sim: installed with the data.
if(RICIMAF_INSTALL)
  install(DIRECTORY scenarios motions DESTINATION ${CMAKE_INSTALL_DATADIR}/ricimaf/examples)
endif()

# A C++ program using the library API directly (IDA simulation and inverse dynamics).
if(TARGET ricimaf_ida)
  add_executable(simulate_api simulate_api.cpp)
  target_link_libraries(simulate_api PRIVATE ricimaf::ida ricimaf_warnings)
endif()

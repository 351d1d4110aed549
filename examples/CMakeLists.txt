# Examples. examples/firmware is a separate project for the arm-none-eabi toolchain
# (cmake/arm-none-eabi.cmake) and is not built from here.

# Scenario and motion files for ricimaf-sim: installed with the data.
install(DIRECTORY scenarios motions DESTINATION ${CMAKE_INSTALL_DATADIR}/ricimaf/examples)

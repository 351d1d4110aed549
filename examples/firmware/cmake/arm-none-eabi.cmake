# Forwarder to the repository's toolchain file. CMake resolves a relative CMAKE_TOOLCHAIN_FILE
# against the build and then the source directory, not the working directory, so
#   cmake -S examples/firmware -B build-fw -DCMAKE_TOOLCHAIN_FILE=cmake/arm-none-eabi.cmake
# run from the repository root lands here.
include(${CMAKE_CURRENT_LIST_DIR}/../../../cmake/arm-none-eabi.cmake)

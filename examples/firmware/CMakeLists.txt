# Firmware example: a RICIMAF motor controller on ricimaf::core with float.
#
# A standalone project. From the repository root:
#   cmake -S examples/firmware -B build-fw -DCMAKE_TOOLCHAIN_FILE=cmake/arm-none-eabi.cmake
#   cmake --build build-fw            # -> build-fw/ricimaf-fw.elf (Cortex-M4F)
# Without the toolchain file the same project builds a host executable that runs a few periods.
cmake_minimum_required(VERSION 3.16)
project(ricimaf_firmware LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE MinSizeRel CACHE STRING "Build type" FORCE)
endif()

get_filename_component(RICIMAF_ROOT ${CMAKE_CURRENT_SOURCE_DIR}/../.. ABSOLUTE)
# Eigen is header-only: taken by path, so the cross build needs no Eigen package in its sysroot.
set(RICIMAF_EIGEN_INCLUDE_DIR /usr/include/eigen3 CACHE PATH "Eigen 3 headers")
if(NOT EXISTS ${RICIMAF_EIGEN_INCLUDE_DIR}/Eigen/Core)
  message(FATAL_ERROR "Eigen not found: set RICIMAF_EIGEN_INCLUDE_DIR (now ${RICIMAF_EIGEN_INCLUDE_DIR})")
endif()

# ricimaf-fw: the full tracking loop (RICIMAF_FW_CONFIG 3); the two smaller configurations of
# main.cpp are built beside it for their sizes (docs/firmware.md, "Size").
function(ricimaf_firmware name config)
  add_executable(${name} main.cpp)
  target_compile_definitions(${name} PRIVATE RICIMAF_FW_CONFIG=${config})
  target_include_directories(${name} PRIVATE ${CMAKE_CURRENT_SOURCE_DIR} ${RICIMAF_ROOT}/include)
  target_include_directories(${name} SYSTEM PRIVATE ${RICIMAF_EIGEN_INCLUDE_DIR})
  # Eigen for firmware: no heap (an allocation would assert, and the nm check of
  # scripts/check-firmware.sh proves none is linked), no eigen_assert (its assert() would pull in
  # printf), no SIMD paths (the M4 has none), no iostream/sstream.
  target_compile_definitions(${name} PRIVATE EIGEN_NO_MALLOC EIGEN_NO_DEBUG EIGEN_DONT_VECTORIZE EIGEN_NO_IO)
  target_compile_options(${name} PRIVATE -Wall -Wextra -Wpedantic)
  if(CMAKE_CROSSCOMPILING)
    set_target_properties(${name} PROPERTIES SUFFIX .elf)
    target_link_options(${name} PRIVATE -Wl,-Map=${CMAKE_CURRENT_BINARY_DIR}/${name}.map)
    find_program(RICIMAF_ARM_SIZE NAMES arm-none-eabi-size)
    if(RICIMAF_ARM_SIZE)
      add_custom_command(TARGET ${name} POST_BUILD COMMAND ${RICIMAF_ARM_SIZE} $<TARGET_FILE:${name}>)
    endif()
  else()
    target_compile_definitions(${name} PRIVATE RICIMAF_FW_HOST_PERIODS=100000)
  endif()
endfunction()

ricimaf_firmware(ricimaf-fw 3)
ricimaf_firmware(ricimaf-fw-odometry 1)
ricimaf_firmware(ricimaf-fw-torque 2)

if(CMAKE_CROSSCOMPILING)
  # The same control period for QEMU's mps2-an386 (qemu/, scripts/check-firmware-qemu.sh).
  add_subdirectory(qemu)
endif()

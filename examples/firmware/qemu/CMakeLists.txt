# The emulated board's build (docs/firmware.md): the firmware's control period (../control_loop.hpp)
# on scripted input for QEMU's mps2-an386 (Cortex-M4F), its files through newlib's semihosting
# (rdimon). A test harness, not a flash image: stdio has a heap, which the flash build (ricimaf-fw)
# is checked not to have. Same compiler flags as the flash build (the toolchain file's).
string(REPLACE "--specs=nosys.specs" "--specs=rdimon.specs" CMAKE_EXE_LINKER_FLAGS "${CMAKE_EXE_LINKER_FLAGS}")
add_executable(ricimaf-fw-qemu pil_main.cpp startup.cpp)
target_include_directories(ricimaf-fw-qemu PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/.. ${RICIMAF_ROOT}/include)
target_include_directories(ricimaf-fw-qemu SYSTEM PRIVATE ${RICIMAF_EIGEN_INCLUDE_DIR})
target_compile_definitions(ricimaf-fw-qemu PRIVATE EIGEN_NO_MALLOC EIGEN_NO_DEBUG EIGEN_DONT_VECTORIZE EIGEN_NO_IO)
target_compile_options(ricimaf-fw-qemu PRIVATE -Wall -Wextra -Wpedantic)
target_link_options(ricimaf-fw-qemu PRIVATE -T${CMAKE_CURRENT_SOURCE_DIR}/mps2_an386.ld -Wl,--gc-sections)
set_target_properties(ricimaf-fw-qemu PROPERTIES SUFFIX .elf LINK_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/mps2_an386.ld)

# CMake toolchain file: bare-metal ARM Cortex-M4F (hard-float FPv4-SP) with the Debian/Ubuntu
# gcc-arm-none-eabi + libnewlib-arm-none-eabi + libstdc++-arm-none-eabi-newlib packages.
#
#   cmake -S examples/firmware -B build-fw -DCMAKE_TOOLCHAIN_FILE=cmake/arm-none-eabi.cmake
#
# Eigen is header-only and architecture-independent, so the host's copy is used by path
# (RICIMAF_EIGEN_INCLUDE_DIR, default /usr/include/eigen3) instead of through find_package, which
# the root-path settings below confine to the cross sysroot.

set(CMAKE_SYSTEM_NAME Generic)
set(CMAKE_SYSTEM_PROCESSOR arm)

set(RICIMAF_ARM_PREFIX arm-none-eabi- CACHE STRING "Prefix of the cross tools (may include a directory)")
set(CMAKE_C_COMPILER ${RICIMAF_ARM_PREFIX}gcc)
set(CMAKE_CXX_COMPILER ${RICIMAF_ARM_PREFIX}g++)
set(CMAKE_ASM_COMPILER ${RICIMAF_ARM_PREFIX}gcc)
set(CMAKE_AR ${RICIMAF_ARM_PREFIX}ar CACHE FILEPATH "")
set(CMAKE_RANLIB ${RICIMAF_ARM_PREFIX}ranlib CACHE FILEPATH "")
set(CMAKE_OBJCOPY ${RICIMAF_ARM_PREFIX}objcopy CACHE FILEPATH "")
set(CMAKE_SIZE ${RICIMAF_ARM_PREFIX}size CACHE FILEPATH "")
set(CMAKE_NM ${RICIMAF_ARM_PREFIX}nm CACHE FILEPATH "")

# Compiler checks build a static library: a bare-metal executable cannot link without a startup
# file and linker script chosen by the project.
set(CMAKE_TRY_COMPILE_TARGET_TYPE STATIC_LIBRARY)

set(RICIMAF_ARM_CPU_FLAGS "-mcpu=cortex-m4 -mthumb -mfpu=fpv4-sp-d16 -mfloat-abi=hard")
# -fno-math-errno: sinf/cosf etc. need not set errno (there is no one to read it), which lets GCC
# use the FPU's vsqrt.f32 inline and keeps newlib's reentrancy structure out of the image.
set(RICIMAF_ARM_COMMON_FLAGS "${RICIMAF_ARM_CPU_FLAGS} -Os -ffunction-sections -fdata-sections -fno-math-errno")
set(CMAKE_C_FLAGS_INIT "${RICIMAF_ARM_COMMON_FLAGS}")
set(CMAKE_CXX_FLAGS_INIT "${RICIMAF_ARM_COMMON_FLAGS} -fno-exceptions -fno-rtti -fno-threadsafe-statics")
set(CMAKE_ASM_FLAGS_INIT "${RICIMAF_ARM_CPU_FLAGS}")
# newlib-nano and the no-OS system-call stubs (libnosys); drop unreferenced sections.
set(CMAKE_EXE_LINKER_FLAGS_INIT "--specs=nano.specs --specs=nosys.specs -Wl,--gc-sections")

# Nothing from the host: libraries, headers and packages only from the cross sysroot, programs
# (code generators and the like) only from the host.
set(CMAKE_FIND_ROOT_PATH /usr/lib/arm-none-eabi)
set(CMAKE_FIND_ROOT_PATH_MODE_PROGRAM NEVER)
set(CMAKE_FIND_ROOT_PATH_MODE_LIBRARY ONLY)
set(CMAKE_FIND_ROOT_PATH_MODE_INCLUDE ONLY)
set(CMAKE_FIND_ROOT_PATH_MODE_PACKAGE ONLY)

set(RICIMAF_EIGEN_INCLUDE_DIR /usr/include/eigen3 CACHE PATH "Eigen 3 headers (header-only: taken by path)")

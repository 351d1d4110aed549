# libFuzzer targets, one per loader (docs/reliability.md): configured with -DRICIMAF_FUZZ=ON and
# clang (Debian: clang and libclang-rt-14-dev); scripts/fuzz.sh builds and runs them.
if(NOT CMAKE_CXX_COMPILER_ID MATCHES "Clang")
  message(FATAL_ERROR "RICIMAF_FUZZ needs clang (libFuzzer): configure with -DCMAKE_CXX_COMPILER=clang++")
endif()
if(NOT TARGET ricimaf::io)
  message(FATAL_ERROR "RICIMAF_FUZZ needs yaml-cpp (ricimaf::io)")
endif()

set(RICIMAF_FUZZ_FLAGS -fsanitize=fuzzer,address,undefined -fno-sanitize-recover=all -fno-omit-frame-pointer -g)
foreach(target params scenario motion tracking log)
  add_executable(fuzz_${target} fuzz_${target}.cpp)
  target_link_libraries(fuzz_${target} PRIVATE ricimaf::io ricimaf_warnings)
  target_compile_options(fuzz_${target} PRIVATE ${RICIMAF_FUZZ_FLAGS})
  target_link_options(fuzz_${target} PRIVATE ${RICIMAF_FUZZ_FLAGS})
endforeach()

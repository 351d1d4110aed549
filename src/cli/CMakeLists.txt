# ricimaf-sim: the command line (docs/files.md). Files, options, terminals and exit codes live
# only here; the libraries below it know none of them.
find_package(Threads REQUIRED)
add_executable(ricimaf-sim main.cpp cmd_simulate.cpp cmd_inverse.cpp cmd_drive.cpp cmd_pullout.cpp cmd_track.cpp cmd_identify.cpp cmd_plan.cpp cmd_export.cpp commands.hpp command_line.hpp
  common.hpp csv_sink.hpp)
target_link_libraries(ricimaf-sim PRIVATE ricimaf::commands ricimaf::io CLI11::CLI11 Threads::Threads ricimaf_warnings)

# Startup: loading and relocating the shared yaml-cpp, SUNDIALS and libstdc++ took ~1 ms of a
# ~5 ms run (docs/performance.md). Debian ships the static archives of all three; when they are
# there, the executable links them (the libraries' CMake targets stay shared for other users).
option(RICIMAF_STATIC_SIM "Link ricimaf-sim against the static yaml-cpp, SUNDIALS and libstdc++" ON)
# Not with sanitizers: their runtimes replace operator new/delete and expect the shared libstdc++. Not with
# SUNDIALS 7 either: the archives found would be the system's 6.x (and 7.x has a sundials_core besides).
if(RICIMAF_STATIC_SIM AND RICIMAF_SUNDIALS_VERSION VERSION_GREATER_EQUAL 7)
  message(STATUS "ricimaf-sim: SUNDIALS ${RICIMAF_SUNDIALS_VERSION}, linking the shared libraries")
elseif(RICIMAF_STATIC_SIM AND CMAKE_CXX_COMPILER_ID STREQUAL "GNU" AND NOT CMAKE_CXX_FLAGS MATCHES "-fsanitize")
  set(_ricimaf_archives "")
  foreach(_lib yaml-cpp sundials_ida sundials_sunlinsoldense sundials_sunmatrixdense sundials_nvecserial)
    find_library(RICIMAF_STATIC_${_lib} NAMES lib${_lib}.a)
    if(RICIMAF_STATIC_${_lib})
      list(APPEND _ricimaf_archives "${RICIMAF_STATIC_${_lib}}")
    else()
      set(_ricimaf_archives "")
      message(STATUS "ricimaf-sim: no static lib${_lib}.a, linking the shared libraries")
      break()
    endif()
  endforeach()
  if(_ricimaf_archives)
    # The archives come first, so they define the symbols; --as-needed then drops the shared
    # libraries the imported targets also name.
    target_link_options(ricimaf-sim PRIVATE -Wl,--as-needed -static-libstdc++ -static-libgcc)
    target_link_libraries(ricimaf-sim PRIVATE ${_ricimaf_archives})
    message(STATUS "ricimaf-sim: static yaml-cpp, SUNDIALS and libstdc++")
  endif()
endif()
if(RICIMAF_INSTALL)
  install(TARGETS ricimaf-sim RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
endif()

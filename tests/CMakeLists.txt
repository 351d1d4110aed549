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

ricimaf_add_test(test_model test_model.cpp)
ricimaf_add_test(test_layout test_layout.cpp)
ricimaf_add_test(test_kinematics test_kinematics.cpp)
ricimaf_add_test(test_constraints test_constraints.cpp)
ricimaf_add_test(test_dynamics test_dynamics.cpp)
ricimaf_add_test(test_loads test_loads.cpp)
ricimaf_add_test(test_rk test_rk.cpp)
ricimaf_add_test(test_no_malloc test_no_malloc.cpp)
ricimaf_add_test(test_stepper test_stepper.cpp)
ricimaf_add_test(test_reference_core test_reference_core.cpp)
ricimaf_add_test(test_roundtrip test_roundtrip.cpp)
# The paper's equations under docs/paper-mapping.md's convention mappings, through library calls.
ricimaf_add_test(test_paper_mapping test_paper_mapping.cpp)
# Closed-loop tracking (docs/model.md section 14): the pieces, then the loop on the core's integrator.
ricimaf_add_test(test_tracking test_tracking.cpp)
ricimaf_add_test(test_tracking_loop test_tracking_loop.cpp)
# The heading mode's stability bound with the stepper drive (b_m N^2 / (H11 - H12), shifted by the yaw coupling).
ricimaf_add_test(test_heading_bound test_heading_bound.cpp)
# The core umbrella header alone, with -fno-exceptions -fno-rtti (firmware settings).
add_executable(core_no_exceptions core_no_exceptions.cpp)
target_link_libraries(core_no_exceptions PRIVATE ricimaf::core ricimaf_warnings)
target_compile_options(core_no_exceptions PRIVATE -fno-exceptions -fno-rtti)
add_test(NAME core_no_exceptions COMMAND core_no_exceptions)

# --- DAE Jacobian and the IDA integrator (ricimaf::ida) --------------------------------------
ricimaf_add_test(test_dae test_dae.cpp)
# The holonomic invariant of paper eq. (24), and its drift along a reduced-ODE run and, when
# ricimaf::ida is built, an IDA run (the IDA part is compiled only then).
ricimaf_add_test(test_paper_holonomic test_paper_holonomic.cpp)
# The wheel-torque inputs (input.hpp) through both integrators (the IDA part only when built).
ricimaf_add_test(test_inputs test_inputs.cpp)
# Components with states of their own (component.hpp): a torque lag through both integrators.
ricimaf_add_test(test_components test_components.cpp)
ricimaf_add_test(test_memory_sink test_memory_sink.cpp)
if(TARGET ricimaf::ida)
  target_link_libraries(test_components PRIVATE ricimaf::ida)
  target_compile_definitions(test_components PRIVATE RICIMAF_TEST_IDA=1)
  target_link_libraries(test_paper_holonomic PRIVATE ricimaf::ida)
  target_compile_definitions(test_paper_holonomic PRIVATE RICIMAF_TEST_IDA=1)
  target_link_libraries(test_inputs PRIVATE ricimaf::ida)
  target_compile_definitions(test_inputs PRIVATE RICIMAF_TEST_IDA=1)
  ricimaf_add_test(test_ida test_ida.cpp LIBS ricimaf::ida)
  if(TARGET ricimaf::io)
    # the stepper drive through the library command (ricimaf::commands): the reference cases, the physics
    ricimaf_add_test(test_drive test_drive.cpp LIBS ricimaf::commands ricimaf::io)
    # the phase currents as states (docs/model.md section 15): the electrical case, the physics, the dynamometer
    ricimaf_add_test(test_electrical test_electrical.cpp LIBS ricimaf::commands ricimaf::io)
    # identify (docs/model.md section 16): the public dataset, the sensitivities, the statistics, bad input
    ricimaf_add_test(test_identify test_identify.cpp LIBS ricimaf::commands ricimaf::io)
    # plan (docs/model.md section 17): the geometry, the closed-form profile, feasibility by drive and inverse, optimality
    ricimaf_add_test(test_plan test_plan.cpp LIBS ricimaf::commands ricimaf::io)
    # docs/files.md's column tables against the columns each command writes (no integration)
    ricimaf_add_test(test_columns_doc test_columns_doc.cpp LIBS ricimaf::commands ricimaf::io)
  endif()
  ricimaf_add_test(test_tracking_ida test_tracking_ida.cpp LIBS ricimaf::ida)
endif()

# --- YAML loaders and CSV (ricimaf::io) -----------------------------------------------------
if(TARGET ricimaf::io)
  ricimaf_add_test(test_io test_io.cpp LIBS ricimaf::io)
  ricimaf_add_test(test_tracking_io test_tracking_io.cpp LIBS ricimaf::io)
  ricimaf_add_test(test_csv_table test_csv_table.cpp LIBS ricimaf::io)
  # The fuzz corpus and regressions replayed through the loaders (the fuzzers need clang: fuzz/).
  ricimaf_add_test(test_fuzz_regressions test_fuzz_regressions.cpp LIBS ricimaf::io)
  target_include_directories(test_fuzz_regressions PRIVATE ${PROJECT_SOURCE_DIR}/fuzz)
  # Pure pursuit (docs/extending.md's worked example): the law, the loop on a circle, the file's keys.
  ricimaf_add_test(test_pure_pursuit test_pure_pursuit.cpp LIBS ricimaf::io)
  # docs/files.md (every key of the parameter, scenario, motion, tracking and experiments files)
  # against the loaders.
  ricimaf_add_test(test_files_doc test_files_doc.cpp LIBS ricimaf::io)
endif()

# --- firmware controller (examples/firmware) in float against the double core ---------------
ricimaf_add_test(test_firmware test_firmware.cpp)
target_include_directories(test_firmware PRIVATE ${PROJECT_SOURCE_DIR}/examples/firmware)

# --- no link or citation of a file outside the repository (docs/model.md, docs/files.md) -------
add_test(NAME citations COMMAND ${CMAKE_COMMAND} -DSOURCE=${PROJECT_SOURCE_DIR} -P ${CMAKE_CURRENT_SOURCE_DIR}/check_citations.cmake)
add_test(NAME citations_refuses COMMAND ${CMAKE_COMMAND} -DSOURCE=${PROJECT_SOURCE_DIR}
         -DWORK=${CMAKE_CURRENT_BINARY_DIR}/citations_refuses -P ${CMAKE_CURRENT_SOURCE_DIR}/check_citations_selftest.cmake)

# --- the include graph: each layer of include/ricimaf/ includes only the layers below it ------
add_test(NAME include_graph COMMAND ${CMAKE_COMMAND} -DSOURCE=${PROJECT_SOURCE_DIR} -P ${CMAKE_CURRENT_SOURCE_DIR}/check_includes.cmake)
add_test(NAME include_graph_refuses COMMAND ${CMAKE_COMMAND} -DSOURCE=${PROJECT_SOURCE_DIR}
         -DWORK=${CMAKE_CURRENT_BINARY_DIR}/include_graph_refuses -P ${CMAKE_CURRENT_SOURCE_DIR}/check_includes_selftest.cmake)

# --- packaging: find_package(ricimaf CONFIG) from an install prefix, and add_subdirectory -----
add_test(NAME packaging
  COMMAND ${CMAKE_COMMAND} -DSOURCE=${PROJECT_SOURCE_DIR} -DBUILD=${PROJECT_BINARY_DIR}
          -DWORK=${CMAKE_CURRENT_BINARY_DIR}/packaging -P ${CMAKE_CURRENT_SOURCE_DIR}/packaging/check_packaging.cmake)

# --- ricimaf-sim, driven through the shell ----------------------------------------------------
if(TARGET ricimaf-sim)
  ricimaf_add_test(test_cli test_cli.cpp)
  add_dependencies(test_cli ricimaf-sim)
  find_package(Threads REQUIRED)
  target_link_libraries(test_cli PRIVATE Threads::Threads) # the FIFO test's reader
  file(MAKE_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}/cli_tmp)
  target_compile_definitions(test_cli PRIVATE RICIMAF_SIM_EXE="$<TARGET_FILE:ricimaf-sim>"
                                              RICIMAF_CLI_TMP="${CMAKE_CURRENT_BINARY_DIR}/cli_tmp")
  # faults around a run (issue #15): signals, closed readers, output errors, bounds; each run a
  # child process of the test
  ricimaf_add_test(test_cli_faults test_cli_faults.cpp)
  add_dependencies(test_cli_faults ricimaf-sim)
  target_compile_definitions(test_cli_faults PRIVATE RICIMAF_SIM_EXE="$<TARGET_FILE:ricimaf-sim>"
                                                     RICIMAF_CLI_TMP="${CMAKE_CURRENT_BINARY_DIR}/cli_tmp")
  # the firmware's control period on the emulated Cortex-M4F (QEMU mps2-an386) against the host
  # float and double builds, on input from ricimaf-sim track (issue #27, docs/firmware.md); skipped
  # (exit 77) without qemu-system-arm or the Arm toolchain; not in a sanitizer build (nothing of
  # it runs sanitized: the host twins are built by the script, the board's by the cross compiler)
  if(NOT CMAKE_CXX_FLAGS MATCHES "-fsanitize")
    add_test(NAME firmware_qemu COMMAND bash ${PROJECT_SOURCE_DIR}/scripts/check-firmware-qemu.sh
                                        $<TARGET_FILE:ricimaf-sim> ${CMAKE_CURRENT_BINARY_DIR}/firmware_qemu 20)
    set_tests_properties(firmware_qemu PROPERTIES SKIP_RETURN_CODE 77 TIMEOUT 900)
  endif()
  # the CLI's CSV sink in-process, with and without its writer threads
  ricimaf_add_test(test_csv_sink test_csv_sink.cpp LIBS ricimaf::commands ricimaf::io CLI11::CLI11 Threads::Threads)
  # --help against the commands' descriptions (ricimaf/commands/command.hpp)
  ricimaf_add_test(test_cli_help test_cli_help.cpp LIBS ricimaf::commands)
  add_dependencies(test_cli_help ricimaf-sim)
  target_compile_definitions(test_cli_help PRIVATE RICIMAF_SIM_EXE="$<TARGET_FILE:ricimaf-sim>"
                                                   RICIMAF_CLI_TMP="${CMAKE_CURRENT_BINARY_DIR}/cli_tmp")
  if(TARGET test_identify) # its command-line case
    add_dependencies(test_identify ricimaf-sim)
    target_compile_definitions(test_identify PRIVATE RICIMAF_SIM_EXE="$<TARGET_FILE:ricimaf-sim>")
  endif()
endif()

# --- export (issue #26, docs/export.md): the URDF and MJCF of a parameter file ----------------
# The exporter and its command line always; the MJCF loaded by MuJoCo (libmujoco-dev) and the URDF
# parsed by urdfdom (liburdfdom-dev) when those are installed (scripts/setup.sh --all installs
# them), otherwise tests that say so and are reported skipped.
if(TARGET ricimaf::io)
  file(MAKE_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR}/export_tmp)
  ricimaf_add_test(test_export test_export.cpp LIBS ricimaf::io)
  target_compile_definitions(test_export PRIVATE RICIMAF_EXPORT_TMP="${CMAKE_CURRENT_BINARY_DIR}/export_tmp")
  if(TARGET ricimaf-sim)
    add_dependencies(test_export ricimaf-sim)
    target_compile_definitions(test_export PRIVATE RICIMAF_SIM_EXE="$<TARGET_FILE:ricimaf-sim>")
  endif()
  # the header and the library, not Debian's mujocoConfig.cmake: its target names
  # /usr/include/libqhull_r, which only libqhull-dev creates
  find_path(RICIMAF_MUJOCO_INCLUDE_DIR mujoco/mujoco.h)
  find_library(RICIMAF_MUJOCO_LIBRARY mujoco)
  find_package(urdfdom CONFIG QUIET)
  find_library(RICIMAF_TINYXML_LIBRARY tinyxml) # urdfdom's own XML library: the transmissions
  if(RICIMAF_MUJOCO_INCLUDE_DIR AND RICIMAF_MUJOCO_LIBRARY)
    ricimaf_add_test(test_export_mujoco test_export_mujoco.cpp LIBS ricimaf::io ${RICIMAF_MUJOCO_LIBRARY})
    target_include_directories(test_export_mujoco PRIVATE ${RICIMAF_MUJOCO_INCLUDE_DIR})
    target_compile_definitions(test_export_mujoco PRIVATE RICIMAF_EXPORT_TMP="${CMAKE_CURRENT_BINARY_DIR}/export_tmp")
  else()
    add_test(NAME test_export_mujoco COMMAND sh -c "echo 'skipped: MuJoCo (libmujoco-dev) not found; scripts/setup.sh --all installs it'; exit 77")
    set_tests_properties(test_export_mujoco PROPERTIES SKIP_RETURN_CODE 77)
  endif()
  if(urdfdom_FOUND AND RICIMAF_TINYXML_LIBRARY)
    ricimaf_add_test(test_export_urdf test_export_urdf.cpp LIBS ricimaf::io ${urdfdom_LIBRARIES} ${RICIMAF_TINYXML_LIBRARY})
    target_include_directories(test_export_urdf PRIVATE ${urdfdom_INCLUDE_DIRS})
  else()
    add_test(NAME test_export_urdf COMMAND sh -c "echo 'skipped: urdfdom (liburdfdom-dev) not found; scripts/setup.sh --all installs it'; exit 77")
    set_tests_properties(test_export_urdf PROPERTIES SKIP_RETURN_CODE 77)
  endif()
endif()

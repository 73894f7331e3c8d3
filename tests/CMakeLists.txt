include(GoogleTest)

# The brute-force collision predictor, the oracle of the engine's fast paths: test code, kept out
# of the engine library.
add_library(brute_force_oracle STATIC oracle.cpp)
target_link_libraries(brute_force_oracle PUBLIC engine)

# Fast unit tests of kernels, calendar, config and helpers.
add_executable(unit_tests test_kernels.cpp test_wall_kernels.cpp test_calendar.cpp test_config.cpp test_common.cpp test_lees_edwards.cpp
  test_correlator.cpp test_huge_pages.cpp)
target_link_libraries(unit_tests PRIVATE engine brute_force_oracle GTest::gtest_main)
gtest_discover_tests(unit_tests PROPERTIES LABELS unit)

# Physics tests: small systems, statistical tolerances stated beside each assertion.
add_executable(physics_tests test_oracle.cpp test_conservation.cpp test_equation_of_state.cpp test_cooling.cpp
  test_shear.cpp test_robustness.cpp test_observers.cpp test_compressed_start.cpp test_checkpoint.cpp
  test_independent_oracle.cpp test_crystallisation_watch.cpp test_channel.cpp)
# (analysis only for its Q6, to judge the compressed start's structure)
target_link_libraries(physics_tests PRIVATE engine brute_force_oracle analysis GTest::gtest_main)
gtest_discover_tests(physics_tests PROPERTIES LABELS physics DISCOVERY_TIMEOUT 30)

# A GoogleTest executable that runs the project's binaries as a user would: each of BINARIES
# (edsim, edstat, edpreset) is passed to it as NAME_BINARY, built first, and its tests get LABEL
# (and PROPERTIES, e.g. TIMEOUT).
function(binary_tests name label)
  cmake_parse_arguments(T "" "" "SOURCES;LIBRARIES;BINARIES;PROPERTIES" ${ARGN})
  add_executable(${name} ${T_SOURCES})
  target_link_libraries(${name} PRIVATE ${T_LIBRARIES} GTest::gtest_main)
  foreach(binary IN LISTS T_BINARIES)
    string(TOUPPER ${binary} upper)
    target_compile_definitions(${name} PRIVATE ${upper}_BINARY="$<TARGET_FILE:${binary}>")
  endforeach()
  add_dependencies(${name} ${T_BINARIES})
  gtest_discover_tests(${name} PROPERTIES LABELS ${label} ${T_PROPERTIES})
endfunction()

# Pipeline tests: the command-line contract, run as a user would.
binary_tests(cli_tests pipeline SOURCES test_cli.cpp LIBRARIES common BINARIES edsim)
# start = "file": restarts from run files, XYZ and H5MD files of other programs, and every refusal.
add_executable(start_file_tests test_start_file.cpp)
target_link_libraries(start_file_tests PRIVATE engine common GTest::gtest_main)
target_compile_definitions(start_file_tests PRIVATE EDSIM_BINARY="$<TARGET_FILE:edsim>"
  START_FILES_SCRIPT="${CMAKE_CURRENT_SOURCE_DIR}/write_start_files.py")
add_dependencies(start_file_tests edsim)
gtest_discover_tests(start_file_tests PROPERTIES LABELS pipeline)
add_test(NAME config_keys_documented
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/check_keys_doc.sh $<TARGET_FILE:edsim> ${CMAKE_SOURCE_DIR}/engine/README.md)
set_tests_properties(config_keys_documented PROPERTIES LABELS pipeline)
add_test(NAME h5md_reader_opens_run_file COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/check_mdanalysis.py $<TARGET_FILE:edsim>
         ${CMAKE_SOURCE_DIR}/analysis/export_gsd.py)
set_tests_properties(h5md_reader_opens_run_file PROPERTIES LABELS pipeline SKIP_RETURN_CODE 77)

# The camera's CSV export reads back in edstat track as the run file does.
add_test(NAME camera_csv_export COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/check_export_tracks.py $<TARGET_FILE:edsim>
         $<TARGET_FILE:edstat> ${CMAKE_SOURCE_DIR}/analysis/export_tracks.py)
set_tests_properties(camera_csv_export PROPERTIES LABELS pipeline)

# The arrows between modules and rooms (docs/architecture.md), from the #include lines.
add_test(NAME include_graph COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/check_include_graph.py ${CMAKE_SOURCE_DIR})
set_tests_properties(include_graph PROPERTIES LABELS unit)

# The tails analysis (study/tails.py) on synthetic tables with known answers.
add_test(NAME tails_analysis COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/test_tails.py ${CMAKE_SOURCE_DIR}/study)
set_tests_properties(tails_analysis PROPERTIES LABELS unit)

# Analysis tests: statistics on synthetic data, and tables of real runs.
add_executable(analysis_tests test_analysis.cpp test_solid_order.cpp)
target_link_libraries(analysis_tests PRIVATE analysis PkgConfig::GSL GTest::gtest_main)
gtest_discover_tests(analysis_tests PROPERTIES LABELS unit)
# edstat track on hand-made track tables with known answers, and on bad ones.
binary_tests(edstat_track_tests unit SOURCES test_track.cpp LIBRARIES analysis BINARIES edstat)
# edsim's virtual camera, and edstat track on its run files.
binary_tests(camera_tests pipeline SOURCES test_camera.cpp LIBRARIES analysis BINARIES edsim edstat)
binary_tests(edstat_tests pipeline SOURCES test_edstat.cpp LIBRARIES analysis BINARIES edsim edstat)
# A sheared run through edsim and edstat against what the test recomputes from its snapshots and
# from the same trajectory re-run through the engine's interface.
binary_tests(edstat_shear_tests pipeline SOURCES test_edstat_shear.cpp LIBRARIES engine analysis common BINARIES edsim edstat)
# The fuzzer of damaged run files and tables for edstat (seconds).
binary_tests(edstat_fuzz_tests robustness SOURCES test_edstat_fuzz.cpp LIBRARIES common BINARIES edsim edstat PROPERTIES TIMEOUT 120)

# edpreset against hostile and mistaken presets: the binary run as make runs it.
add_executable(preset_cli_tests test_preset_cli.cpp)
target_link_libraries(preset_cli_tests PRIVATE tools_version GTest::gtest_main)
target_compile_definitions(preset_cli_tests PRIVATE EDPRESET_BINARY="$<TARGET_FILE:edpreset>"
  SOURCE_DIR="${CMAKE_SOURCE_DIR}" BUILD_DIR="${CMAKE_BINARY_DIR}")
add_dependencies(preset_cli_tests edpreset)
gtest_discover_tests(preset_cli_tests TEST_PREFIX preset. PROPERTIES LABELS robustness)

# The study DAG on the ci preset (make, edpreset, edsim, edstat, gnuplot, pandoc together).
foreach(case incremental parallel methods preset-errors)
  add_test(NAME study_${case}
           COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/study_pipeline.sh ${CMAKE_SOURCE_DIR} ${CMAKE_BINARY_DIR} ${case})
  set_tests_properties(study_${case} PROPERTIES LABELS pipeline TIMEOUT 600)
endforeach()

# The study under Slurm (slurm-wlm, munge: daemons started by the script for one localhost node):
# every simulation an srun step, and a run ended by its time limit resumed. 77 means skipped.
foreach(case study time-limit)
  add_test(NAME slurm_${case}
           COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/slurm_study.sh ${CMAKE_SOURCE_DIR} ${CMAKE_BINARY_DIR} ${case})
  set_tests_properties(slurm_${case} PROPERTIES LABELS pipeline TIMEOUT 600 SKIP_RETURN_CODE 77)
endforeach()

# Robustness: bad input, full disks, kills and concurrent writers, as a hostile user would try them.
binary_tests(edsim_robustness_tests robustness SOURCES test_edsim_robustness.cpp LIBRARIES engine BINARIES edsim)

# A checkpoint made from an earlier config is dropped by the Makefile's run rule, not resumed.
add_test(NAME study_checkpoint-config
         COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/study_pipeline.sh ${CMAKE_SOURCE_DIR} ${CMAKE_BINARY_DIR} checkpoint-config)
set_tests_properties(study_checkpoint-config PROPERTIES LABELS robustness TIMEOUT 300)

# The version outside a git checkout: a hash of the sources, which changes with them.
add_test(NAME version_outside_git COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/check_version_outside_git.sh ${CMAKE_SOURCE_DIR})
set_tests_properties(version_outside_git PROPERTIES LABELS robustness)

find_package(GTest REQUIRED)
include(GoogleTest)

set(SHIPLAND_TEST_DEFS SHIPLAND_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

add_executable(shipland_unit_tests
  unit/test_kinematics.cpp
  unit/test_relative_model.cpp
  unit/test_observer.cpp
  unit/test_waves.cpp
  unit/test_descent.cpp
  unit/test_landing.cpp
  unit/test_landing_window.cpp
  unit/test_deck_predictor.cpp
  unit/test_deck_estimator.cpp
  unit/test_rotor_lag.cpp
  unit/test_wind.cpp
  unit/test_wind_over_deck.cpp
  unit/test_controller.cpp
  unit/test_closed_loop.cpp
  unit/test_config.cpp
  unit/test_ladder.cpp
  unit/test_deployment.cpp
  unit/test_replay.cpp
  unit/test_roles.cpp
  unit/test_role_state.cpp)
target_link_libraries(shipland_unit_tests PRIVATE shipland_config shipland_io shipland_sim shipland_motion
                                                  GTest::gtest_main)
target_compile_definitions(shipland_unit_tests PRIVATE ${SHIPLAND_TEST_DEFS})
gtest_discover_tests(shipland_unit_tests DISCOVERY_TIMEOUT 60 PROPERTIES LABELS unit)

# The component runtime, the recorder and the monitor without processes (a loopback bus).
add_executable(shipland_runtime_tests unit/test_runtime.cpp unit/test_realtime_bindings.cpp
  unit/test_aggregator.cpp unit/test_faults.cpp
  unit/test_recorder.cpp unit/test_mcap.cpp
  unit/test_launch_plan.cpp unit/test_supervision.cpp unit/test_run_figures.cpp
  unit/test_state_transfer.cpp unit/test_failovers.cpp unit/test_fields.cpp)
target_link_libraries(shipland_runtime_tests PRIVATE shipland_component shipland_recording
                                                     shipland_monitor shipland_launch GTest::gtest_main)
target_compile_definitions(shipland_runtime_tests PRIVATE ${SHIPLAND_TEST_DEFS})
gtest_discover_tests(shipland_runtime_tests DISCOVERY_TIMEOUT 60 PROPERTIES LABELS unit
  ENVIRONMENT SKIP_DEFAULT_XML_FILE=1)

# What every reader refuses, with the DDS glue and the scenario reader alone.
add_executable(shipland_validation_tests unit/test_validation.cpp unit/test_standby.cpp)
target_link_libraries(shipland_validation_tests PRIVATE shipland_dds shipland_config GTest::gtest_main)
target_compile_definitions(shipland_validation_tests PRIVATE ${SHIPLAND_TEST_DEFS})
gtest_discover_tests(shipland_validation_tests DISCOVERY_TIMEOUT 60 PROPERTIES LABELS unit
  ENVIRONMENT SKIP_DEFAULT_XML_FILE=1)

# A step allocates nothing: the libraries every process links, with the C library's malloc
# family replaced in this program so that every heap allocation is counted.
add_executable(shipland_no_alloc_tests unit/test_no_alloc.cpp)
target_link_libraries(shipland_no_alloc_tests PRIVATE shipland_config shipland_sim GTest::gtest_main)
target_compile_definitions(shipland_no_alloc_tests PRIVATE ${SHIPLAND_TEST_DEFS})
# Names in the call stacks SHIPLAND_NO_ALLOC_TRACE prints.
set_target_properties(shipland_no_alloc_tests PROPERTIES ENABLE_EXPORTS ON)
gtest_discover_tests(shipland_no_alloc_tests DISCOVERY_TIMEOUT 60 PROPERTIES LABELS unit)

# The command line as a user runs it.
add_test(NAME cli.sim_repeatable_and_plot
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/sim_repeatable.sh $<TARGET_FILE:shipland>
          ${PROJECT_SOURCE_DIR}/configs/paper.yaml ${CMAKE_CURRENT_BINARY_DIR}/cli_sim)
add_test(NAME cli.errors
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/errors.sh $<TARGET_FILE:shipland>
          ${PROJECT_SOURCE_DIR}/configs/paper.yaml ${CMAKE_CURRENT_BINARY_DIR}/cli_errors)
add_test(NAME cli.topology_readme
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/topology_readme.sh $<TARGET_FILE:shipland>
          ${PROJECT_SOURCE_DIR}/README.md)
add_test(NAME cli.sim_reference
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/sim_reference.sh $<TARGET_FILE:shipland>
          ${PROJECT_SOURCE_DIR}/configs/paper.yaml ${CMAKE_CURRENT_BINARY_DIR}/cli_sim_reference
          ${CMAKE_CURRENT_SOURCE_DIR}/reference/paper_trajectory_every50.csv)
add_test(NAME cli.sim_reference_sea_state_4
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/sim_reference.sh $<TARGET_FILE:shipland>
          ${PROJECT_SOURCE_DIR}/configs/sea_state_4.yaml ${CMAKE_CURRENT_BINARY_DIR}/cli_sim_reference_ss4
          ${CMAKE_CURRENT_SOURCE_DIR}/reference/sea_state_4_trajectory_every100.csv.gz idealised)
add_test(NAME cli.sweep
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/sweep.sh $<TARGET_FILE:shipland>
          ${PROJECT_SOURCE_DIR}/configs ${CMAKE_CURRENT_BINARY_DIR}/cli_sweep)
set_tests_properties(cli.sim_repeatable_and_plot cli.errors cli.topology_readme cli.sim_reference
  cli.sim_reference_sea_state_4 cli.sweep PROPERTIES LABELS cli)

# The code is as .clang-format says (the house style, enforced here rather than by habit).
add_test(NAME style.clang_format COMMAND bash ${PROJECT_SOURCE_DIR}/tools/format_check.sh)
set_tests_properties(style.clang_format PROPERTIES LABELS style)

# DDS glue. Every DDS test process ignores a stray DEFAULT_FASTRTPS_PROFILES.xml in its working
# directory (SKIP_DEFAULT_XML_FILE is the name Fast DDS 2.9 reads), and a fixture first removes
# shared-memory files that crashed runs left in /dev/shm.
add_executable(shipland_dds_tests dds/test_dds.cpp)
target_link_libraries(shipland_dds_tests PRIVATE shipland_dds shipland_launch GTest::gtest_main)
add_test(NAME dds.shm_clean COMMAND fastdds shm clean)
set_tests_properties(dds.shm_clean PROPERTIES FIXTURES_SETUP dds_shm LABELS dds)
gtest_discover_tests(shipland_dds_tests DISCOVERY_TIMEOUT 60
  PROPERTIES LABELS dds FIXTURES_REQUIRED dds_shm ENVIRONMENT SKIP_DEFAULT_XML_FILE=1)
# Each component's binding exiting early on real DDS while its inputs are still published.
add_executable(shipland_component_exit_tests dds/test_component_exit.cpp)
target_link_libraries(shipland_component_exit_tests PRIVATE shipland_component shipland_launch
  GTest::gtest_main)
target_compile_definitions(shipland_component_exit_tests PRIVATE ${SHIPLAND_TEST_DEFS})
gtest_discover_tests(shipland_component_exit_tests DISCOVERY_TIMEOUT 60
  PROPERTIES LABELS dds FIXTURES_REQUIRED dds_shm ENVIRONMENT SKIP_DEFAULT_XML_FILE=1)

# Multi-process integration tests: real component executables, each run on a domain of its
# own (`shipland launch` claims a free one), after the shared-memory clean-up fixture.
set(SHIPLAND_IT ${CMAKE_CURRENT_SOURCE_DIR}/integration)
set(SHIPLAND_PAPER ${PROJECT_SOURCE_DIR}/configs/paper.yaml)
# shipland_integration_test(NAME BINARY [ARGS...]): runs integration/NAME.sh with BINARY, the
# paper's scenario, a work directory of its own and ARGS.
function(shipland_integration_test name binary)
  add_test(NAME integration.${name}
    COMMAND bash ${SHIPLAND_IT}/${name}.sh ${binary} ${SHIPLAND_PAPER}
            ${CMAKE_CURRENT_BINARY_DIR}/it_${name} ${ARGN})
  set_tests_properties(integration.${name} PROPERTIES LABELS integration
    FIXTURES_REQUIRED dds_shm TIMEOUT 600 ENVIRONMENT SKIP_DEFAULT_XML_FILE=1)
endfunction()
shipland_integration_test(lockstep_matches_sim $<TARGET_FILE:shipland>)
shipland_integration_test(lockstep_reference $<TARGET_FILE:shipland>)
shipland_integration_test(realtime_closes_loop $<TARGET_FILE:shipland>)
shipland_integration_test(status_rate $<TARGET_FILE:shipland>)
shipland_integration_test(kill_component $<TARGET_FILE:shipland>)
shipland_integration_test(standby $<TARGET_FILE:shipland>)
shipland_integration_test(standby_restart $<TARGET_FILE:shipland>)
shipland_integration_test(launch_stalled $<TARGET_FILE:shipland>)
shipland_integration_test(deadline_after_last_step $<TARGET_FILE:shipland>)
shipland_integration_test(component_errors $<TARGET_FILE_DIR:shipland>)
shipland_integration_test(interrupt_and_freeze $<TARGET_FILE:shipland>)
shipland_integration_test(replay $<TARGET_FILE:shipland>)
shipland_integration_test(sea_state $<TARGET_FILE:shipland>)
shipland_integration_test(landing $<TARGET_FILE:shipland>)
shipland_integration_test(landing_wave_off $<TARGET_FILE:shipland>)
shipland_integration_test(realtime_sched $<TARGET_FILE:shipland>)
shipland_integration_test(replay_errors $<TARGET_FILE_DIR:shipland>)
shipland_integration_test(replay_rate $<TARGET_FILE:shipland>
  ${PROJECT_SOURCE_DIR}/configs/vessel_jonswap_hs0.2_tp8.csv)
shipland_integration_test(metrics $<TARGET_FILE:shipland>)
shipland_integration_test(monitor $<TARGET_FILE:shipland>)
shipland_integration_test(monitor_realtime $<TARGET_FILE:shipland>)
shipland_integration_test(bench_runs $<TARGET_FILE:shipland>)
shipland_integration_test(failsafe_freeze $<TARGET_FILE:shipland>)
shipland_integration_test(failsafe_forged $<TARGET_FILE:shipland>)
shipland_integration_test(failsafe_chaos $<TARGET_FILE_DIR:shipland>)
# The failsafe tests that assert what a realtime loop saw run alone: two realtime runs of five
# processes each on two cores starve each other into real (and correctly reported) staleness.
set_tests_properties(integration.failsafe_freeze integration.failsafe_forged PROPERTIES RUN_SERIAL TRUE)
shipland_integration_test(failsafe_recorder_divergence $<TARGET_FILE:shipland>)
shipland_integration_test(recording_truth $<TARGET_FILE:shipland>)
# MCAP: read back by the libraries Foxglove uses (tools/setup.sh installs them into build/npm).
shipland_integration_test(mcap_export $<TARGET_FILE:shipland> ${CMAKE_BINARY_DIR}/npm)
shipland_integration_test(mcap_record $<TARGET_FILE:shipland> ${CMAKE_BINARY_DIR}/npm)
shipland_integration_test(mcap_replay $<TARGET_FILE:shipland> ${CMAKE_BINARY_DIR}/npm)
shipland_integration_test(noisy_replay $<TARGET_FILE:shipland> ${CMAKE_BINARY_DIR}/npm)
shipland_integration_test(ros2_live $<TARGET_FILE:shipland>)
# The ROS 2 interface package: its messages are the IDL's (tools/ros2_msgs.py --check), and
# bytes written from them decode in shipland and back (the ROS 2 libraries Foxglove uses).
add_executable(shipland_cdr_echo mcap/cdr_echo.cpp)
add_executable(shipland_ros2_peer mcap/ros2_peer.cpp)
target_link_libraries(shipland_ros2_peer PRIVATE shipland_idl shipland_idl_ros2)
target_link_libraries(shipland_cdr_echo PRIVATE shipland_dds)
add_test(NAME ros2.messages_are_the_idl COMMAND python3 ${PROJECT_SOURCE_DIR}/tools/ros2_msgs.py --check)
add_test(NAME ros2.messages_round_trip
  COMMAND bash -c "mkdir -p ros2_msgs && node ${CMAKE_CURRENT_SOURCE_DIR}/mcap/check_ros2_msgs.cjs ${PROJECT_SOURCE_DIR}/ros2/shipland_msgs/msg $<TARGET_FILE:shipland_cdr_echo> ros2_msgs"
  WORKING_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
set_tests_properties(ros2.messages_are_the_idl PROPERTIES LABELS unit)
# Label npm: it needs the packages tools/setup.sh installs into build/npm (not the sanitizer builds').
set_tests_properties(ros2.messages_round_trip PROPERTIES LABELS npm
  ENVIRONMENT SHIPLAND_NPM=${CMAKE_BINARY_DIR}/npm)
# Loads the machine's two cores itself: alone, so that the load is the one it sets.
shipland_integration_test(recorder_load $<TARGET_FILE:shipland>)
set_tests_properties(integration.recorder_load PROPERTIES RUN_SERIAL TRUE)
# The niceness of what a launch starts (root: it raises priorities; skipped, with the reason,
# without it).
shipland_integration_test(launch_priority $<TARGET_FILE:shipland>)
shipland_integration_test(shm_transport $<TARGET_FILE:shipland>)
shipland_integration_test(launch_paths $<TARGET_FILE:shipland>)
shipland_integration_test(exit_codes $<TARGET_FILE:shipland>)
shipland_integration_test(discovery_server_life $<TARGET_FILE:shipland>)
# Counts the launches of this machine: alone.
shipland_integration_test(monitor_attach $<TARGET_FILE:shipland>)
set_tests_properties(integration.monitor_attach PROPERTIES RUN_SERIAL TRUE)
# Installed files alone (root hides the source and build trees in a mount namespace), and the
# Debian package (root: dpkg; reported as skipped, with the reason, without it). The package
# test installs into /usr and builds the package in the build tree: alone.
shipland_integration_test(install_prefix $<TARGET_FILE:shipland> ${CMAKE_BINARY_DIR})
shipland_integration_test(debian_package $<TARGET_FILE:shipland> ${CMAKE_BINARY_DIR})
set_tests_properties(integration.debian_package PROPERTIES SKIP_RETURN_CODE 77 RUN_SERIAL TRUE)
set_tests_properties(integration.launch_priority integration.realtime_sched PROPERTIES SKIP_RETURN_CODE 77)
# Deployment over two hosts: network namespaces (root; reported as skipped, with the reason,
# where they cannot be made).
shipland_integration_test(deploy_errors $<TARGET_FILE:shipland> ${PROJECT_SOURCE_DIR}/deploy)
shipland_integration_test(two_hosts $<TARGET_FILE:shipland> ${PROJECT_SOURCE_DIR}/deploy/ship-air.yaml)
shipland_integration_test(link_cut $<TARGET_FILE:shipland> ${PROJECT_SOURCE_DIR}/deploy/ship-air.yaml)
set_tests_properties(integration.two_hosts integration.link_cut PROPERTIES SKIP_RETURN_CODE 77)
# DDS Security: one host, and across the two namespaces with a capture of the link.
shipland_integration_test(security $<TARGET_FILE:shipland>)
shipland_integration_test(security_two_hosts $<TARGET_FILE:shipland>
  ${PROJECT_SOURCE_DIR}/deploy/ship-air.yaml)
set_tests_properties(integration.security_two_hosts PROPERTIES SKIP_RETURN_CODE 77)
shipland_integration_test(standby_two_hosts $<TARGET_FILE:shipland>)
set_tests_properties(integration.standby_two_hosts PROPERTIES SKIP_RETURN_CODE 77)
# The realtime tests that measure the flight or the pace on the steady clock run alone, so that
# the other multi-process tests do not take their CPU (status_rate and monitor_realtime assert
# properties of what was recorded and seen, whatever the load: they need not).
set_tests_properties(integration.realtime_closes_loop integration.replay_rate
  integration.bench_runs integration.link_cut PROPERTIES RUN_SERIAL TRUE)
add_subdirectory(fuzz)

find_package(GTest REQUIRED)
include(GoogleTest)

set(SHIPLAND_TEST_DEFS SHIPLAND_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

add_executable(shipland_unit_tests
  unit/test_kinematics.cpp
  unit/test_relative_model.cpp
  unit/test_observer.cpp
  unit/test_controller.cpp
  unit/test_closed_loop.cpp
  unit/test_config.cpp
  unit/test_replay.cpp)
target_link_libraries(shipland_unit_tests PRIVATE shipland_config shipland_io shipland_sim shipland_replay
                                                  GTest::gtest_main)
target_compile_definitions(shipland_unit_tests PRIVATE ${SHIPLAND_TEST_DEFS})
gtest_discover_tests(shipland_unit_tests DISCOVERY_TIMEOUT 60 PROPERTIES LABELS unit)

# The core and the simulator compiled again with Eigen's runtime allocation guard, so that a
# test can assert a step allocates nothing (the guard only exists where Eigen code is compiled
# with EIGEN_RUNTIME_NO_MALLOC).
add_executable(shipland_no_alloc_tests unit/test_no_alloc.cpp ${SHIPLAND_CORE_SOURCE_FILES}
  ${PROJECT_SOURCE_DIR}/common/sim/src/simulator.cpp)
target_include_directories(shipland_no_alloc_tests PRIVATE
  ${PROJECT_SOURCE_DIR}/common/core/include ${PROJECT_SOURCE_DIR}/common/sim/include)
target_compile_definitions(shipland_no_alloc_tests PRIVATE EIGEN_RUNTIME_NO_MALLOC)
# eigen_assert, which the guard reports through, is compiled out under NDEBUG.
target_compile_options(shipland_no_alloc_tests PRIVATE -UNDEBUG)
target_link_libraries(shipland_no_alloc_tests PRIVATE Eigen3::Eigen GTest::gtest_main)
gtest_discover_tests(shipland_no_alloc_tests DISCOVERY_TIMEOUT 60 PROPERTIES LABELS unit)

# The command line as a user runs it.
add_test(NAME cli.sim_repeatable_and_plot
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/sim_repeatable.sh $<TARGET_FILE:shipland>
          ${PROJECT_SOURCE_DIR}/configs/paper.yaml ${CMAKE_CURRENT_BINARY_DIR}/cli_sim)
add_test(NAME cli.errors
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/cli/errors.sh $<TARGET_FILE:shipland>
          ${PROJECT_SOURCE_DIR}/configs/paper.yaml ${CMAKE_CURRENT_BINARY_DIR}/cli_errors)
set_tests_properties(cli.sim_repeatable_and_plot cli.errors PROPERTIES LABELS cli)

# DDS glue. Every DDS test process ignores a stray DEFAULT_FASTRTPS_PROFILES.xml in its working
# directory (SKIP_DEFAULT_XML_FILE is the name Fast DDS 2.9 reads), and a fixture first removes
# shared-memory files that crashed runs left in /dev/shm.
add_executable(shipland_dds_tests dds/test_dds.cpp)
target_link_libraries(shipland_dds_tests PRIVATE shipland_dds GTest::gtest_main)
add_test(NAME dds.shm_clean COMMAND fastdds shm clean)
set_tests_properties(dds.shm_clean PROPERTIES FIXTURES_SETUP dds_shm LABELS dds)
gtest_discover_tests(shipland_dds_tests DISCOVERY_TIMEOUT 60
  PROPERTIES LABELS dds FIXTURES_REQUIRED dds_shm ENVIRONMENT SKIP_DEFAULT_XML_FILE=1)

# Multi-process integration tests: real component executables, each run on a domain of its
# own (`shipland launch` claims a free one), after the shared-memory clean-up fixture.
set(SHIPLAND_IT ${CMAKE_CURRENT_SOURCE_DIR}/integration)
set(SHIPLAND_PAPER ${PROJECT_SOURCE_DIR}/configs/paper.yaml)
add_test(NAME integration.lockstep_matches_sim
  COMMAND bash ${SHIPLAND_IT}/lockstep_matches_sim.sh $<TARGET_FILE:shipland> ${SHIPLAND_PAPER}
          ${CMAKE_CURRENT_BINARY_DIR}/it_lockstep)
add_test(NAME integration.realtime_closes_loop
  COMMAND bash ${SHIPLAND_IT}/realtime_closes_loop.sh $<TARGET_FILE:shipland> ${SHIPLAND_PAPER}
          ${CMAKE_CURRENT_BINARY_DIR}/it_realtime)
add_test(NAME integration.kill_component
  COMMAND bash ${SHIPLAND_IT}/kill_component.sh $<TARGET_FILE:shipland> ${SHIPLAND_PAPER}
          ${CMAKE_CURRENT_BINARY_DIR}/it_kill)
add_test(NAME integration.component_errors
  COMMAND bash ${SHIPLAND_IT}/component_errors.sh $<TARGET_FILE_DIR:shipland> ${SHIPLAND_PAPER}
          ${CMAKE_CURRENT_BINARY_DIR}/it_component_errors)
add_test(NAME integration.interrupt_and_freeze
  COMMAND bash ${SHIPLAND_IT}/interrupt_and_freeze.sh $<TARGET_FILE:shipland> ${SHIPLAND_PAPER}
          ${CMAKE_CURRENT_BINARY_DIR}/it_interrupt)
add_test(NAME integration.replay
  COMMAND bash ${SHIPLAND_IT}/replay.sh $<TARGET_FILE:shipland> ${SHIPLAND_PAPER}
          ${CMAKE_CURRENT_BINARY_DIR}/it_replay)
add_test(NAME integration.replay_errors
  COMMAND bash ${SHIPLAND_IT}/replay_errors.sh $<TARGET_FILE_DIR:shipland> ${SHIPLAND_PAPER}
          ${CMAKE_CURRENT_BINARY_DIR}/it_replay_errors)
add_test(NAME integration.replay_rate
  COMMAND bash ${SHIPLAND_IT}/replay_rate.sh $<TARGET_FILE:shipland> ${SHIPLAND_PAPER}
          ${CMAKE_CURRENT_BINARY_DIR}/it_replay_rate
          ${PROJECT_SOURCE_DIR}/configs/vessel_jonswap_hs0.2_tp8.csv)
set_tests_properties(integration.replay_rate PROPERTIES RUN_SERIAL TRUE)
add_test(NAME integration.metrics
  COMMAND bash ${SHIPLAND_IT}/metrics.sh $<TARGET_FILE:shipland> ${SHIPLAND_PAPER}
          ${CMAKE_CURRENT_BINARY_DIR}/it_metrics)
add_test(NAME integration.monitor
  COMMAND bash ${SHIPLAND_IT}/monitor.sh $<TARGET_FILE:shipland> ${SHIPLAND_PAPER}
          ${CMAKE_CURRENT_BINARY_DIR}/it_monitor)
set_tests_properties(integration.lockstep_matches_sim integration.realtime_closes_loop
  integration.kill_component integration.component_errors integration.interrupt_and_freeze
  integration.replay integration.replay_errors integration.replay_rate integration.monitor
  integration.metrics
  PROPERTIES LABELS integration FIXTURES_REQUIRED dds_shm TIMEOUT 600
             ENVIRONMENT SKIP_DEFAULT_XML_FILE=1)
# The realtime test measures closed-loop behaviour on the steady clock: it runs alone, so that
# the other multi-process tests do not take its CPU.
set_tests_properties(integration.realtime_closes_loop PROPERTIES RUN_SERIAL TRUE)

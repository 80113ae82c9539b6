# Fuzz targets of every parser of what users and other machines hand shipland: scenario and
# deployment YAML, CSV motion logs, MCAP motion streams, recordings, and samples off the wire
# through the readers' validation. In every build each target's code runs once over its seed
# corpus (corpus/NAME) and the crash inputs kept from earlier runs (regressions/NAME), as a unit
# test. With SHIPLAND_FUZZ (clang: tools/fuzz.sh) each is also a libFuzzer binary with
# AddressSanitizer and UBSan, run for SHIPLAND_FUZZ_SECONDS by a test of label fuzz.
set(SHIPLAND_FUZZ_SECONDS 60 CACHE STRING "seconds each fuzz target runs (label fuzz)")

function(shipland_fuzz_target name)
  set(inputs ${CMAKE_CURRENT_SOURCE_DIR}/corpus/${name} ${CMAKE_CURRENT_SOURCE_DIR}/regressions/${name})
  add_executable(fuzz_regress_${name} fuzz_${name}.cpp driver.cpp)
  target_link_libraries(fuzz_regress_${name} PRIVATE ${ARGN})
  add_test(NAME fuzz_regressions.${name} COMMAND fuzz_regress_${name} ${inputs})
  set_tests_properties(fuzz_regressions.${name} PROPERTIES LABELS unit
    ENVIRONMENT SKIP_DEFAULT_XML_FILE=1)
  if(SHIPLAND_FUZZ)
    add_executable(fuzz_${name} fuzz_${name}.cpp)
    target_link_options(fuzz_${name} PRIVATE -fsanitize=fuzzer)
    target_link_libraries(fuzz_${name} PRIVATE ${ARGN})
    add_test(NAME fuzz.${name}
      COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/run_fuzz.sh $<TARGET_FILE:fuzz_${name}> ${name}
              ${CMAKE_CURRENT_BINARY_DIR}/work_${name} ${SHIPLAND_FUZZ_SECONDS})
    set_tests_properties(fuzz.${name} PROPERTIES LABELS fuzz TIMEOUT 1200
      ENVIRONMENT SKIP_DEFAULT_XML_FILE=1)
  endif()
endfunction()

shipland_fuzz_target(scenario shipland_config)
shipland_fuzz_target(deployment shipland_config)
shipland_fuzz_target(motion_csv shipland_motion)
shipland_fuzz_target(motion_mcap shipland_vessels)
shipland_fuzz_target(recording shipland_recording)
shipland_fuzz_target(samples shipland_recording shipland_dds)
shipland_fuzz_target(role_state shipland_sim)

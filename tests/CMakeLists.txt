add_library(delta_test_support STATIC support/test_domain.cpp support/child_process.cpp)
target_include_directories(delta_test_support PUBLIC support)
target_compile_definitions(delta_test_support PRIVATE
  DELTA_DEFAULT_BIN_DIR="${CMAKE_BINARY_DIR}/bin" DELTA_DEFAULT_SOURCE_DIR="${CMAKE_SOURCE_DIR}")
target_link_libraries(delta_test_support PUBLIC delta_runtime GTest::gtest GTest::gtest_main GTest::gmock)

add_subdirectory(runtime)
add_subdirectory(component)
add_subdirectory(lint)

# libFuzzer target for the Spinal decoder, built with clang when it is available (the project
# itself builds with the default compiler); a short smoke run is a unit test.
find_program(DELTA_CLANGXX NAMES clang++-14 clang++)
if(DELTA_CLANGXX)
  set(FUZZ_BIN ${CMAKE_BINARY_DIR}/bin/spinal_fuzz)
  set(FUZZ_SRC ${CMAKE_CURRENT_SOURCE_DIR}/fuzz/spinal_fuzz.cpp
               ${CMAKE_SOURCE_DIR}/components/lib/spinal/src/frame.cpp)
  set(SPINAL_INC ${CMAKE_SOURCE_DIR}/components/lib/spinal/include/delta/spinal)
  set(FUZZ_DEPS ${FUZZ_SRC} ${CMAKE_SOURCE_DIR}/components/lib/core/include/delta/core/time.hpp ${SPINAL_INC}/frame.hpp ${SPINAL_INC}/ros1_codec.hpp ${SPINAL_INC}/spinal_msgs.hpp
                ${SPINAL_INC}/ros_msgs.hpp)
  add_custom_command(OUTPUT ${FUZZ_BIN}
    COMMAND ${DELTA_CLANGXX} -std=c++20 -O1 -g -fsanitize=fuzzer,address,undefined
            -I${CMAKE_SOURCE_DIR}/components/lib/spinal/include -I${CMAKE_SOURCE_DIR}/components/lib/core/include
            ${FUZZ_SRC} -o ${FUZZ_BIN}
    DEPENDS ${FUZZ_DEPS}
    COMMENT "Building the libFuzzer target spinal_fuzz with ${DELTA_CLANGXX}")
  # The same target without sanitizers, 8x faster, for long runs (delta bench fuzz --fast replays
  # what it finds through the sanitizer build).
  set(FUZZ_FAST_BIN ${CMAKE_BINARY_DIR}/bin/spinal_fuzz_fast)
  add_custom_command(OUTPUT ${FUZZ_FAST_BIN}
    COMMAND ${DELTA_CLANGXX} -std=c++20 -O1 -g -fsanitize=fuzzer
            -I${CMAKE_SOURCE_DIR}/components/lib/spinal/include -I${CMAKE_SOURCE_DIR}/components/lib/core/include
            ${FUZZ_SRC} -o ${FUZZ_FAST_BIN}
    DEPENDS ${FUZZ_DEPS}
    COMMENT "Building the libFuzzer target spinal_fuzz_fast (no sanitizers) with ${DELTA_CLANGXX}")
  add_custom_target(spinal_fuzz ALL DEPENDS ${FUZZ_BIN} ${FUZZ_FAST_BIN})
  add_test(NAME unit.SpinalFuzzSmoke
    COMMAND sh -c "rm -rf \"$0\" && mkdir -p \"$0\" && \"$1\" -seed=1 -runs=30000 -max_len=2048 \"$0\" \"$2\""
            ${CMAKE_BINARY_DIR}/fuzz_work ${FUZZ_BIN} ${CMAKE_CURRENT_SOURCE_DIR}/data/spinal_corpus)
  set_tests_properties(unit.SpinalFuzzSmoke PROPERTIES LABELS unit TIMEOUT 300)
else()
  message(STATUS "clang++ not found: the spinal_fuzz target and its smoke test are skipped")
endif()

delta_add_gtest(sil_tests LABEL unit
  SOURCES sil/spinal_emulator_test.cpp sil/twin_test.cpp sil/scene_test.cpp sil/magnet_test.cpp sil/bridge_in_process_test.cpp sil/spinal_link_lockstep_test.cpp
  LIBS delta_emulated_spinal delta_spinal_bridge delta_twin delta_components)

delta_add_gtest(scenario_tests LABEL scenario TIMEOUT 200
  SOURCES scenario/hover_test.cpp scenario/ground_test.cpp scenario/campaign_test.cpp scenario/golden_test.cpp
    scenario/grasp_flight_test.cpp scenario/transport_test.cpp
  LIBS delta_scenario delta_runtime delta_launch Eigen3::Eigen nlohmann_json::nlohmann_json OpenSSL::Crypto)
add_dependencies(scenario_tests delta_host delta delta_sim)

# The fault-drill matrix: 50 real-time runs of about 20 s each, alone on the machine.
delta_add_gtest(drill_tests LABEL scenario TIMEOUT 200
  SOURCES scenario/drill_test.cpp
  LIBS delta_scenario delta_runtime Eigen3::Eigen nlohmann_json::nlohmann_json)
add_dependencies(drill_tests delta_host delta delta_sim)

# Two hosts over a real link (network namespaces and a veth pair the script creates and deletes;
# root only, skipped with a message otherwise). Its own namespaces: the domain id cannot collide.
# Real time, so alone on the machine as the scenario tests are.
add_test(NAME scenario.TwoHosts.ThePoseAndItsEchoCrossTheLinkAndRideThroughACablePull
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/deployment/two_host_test.sh ${CMAKE_BINARY_DIR}/bin 141)
set_tests_properties(scenario.TwoHosts.ThePoseAndItsEchoCrossTheLinkAndRideThroughACablePull
  PROPERTIES LABELS scenario RUN_SERIAL TRUE TIMEOUT 120 SKIP_RETURN_CODE 77)
# A flight across the link: the twin and the onboard stack in one namespace, the operator
# (delta cmd, the joystick client) in the other; a 13 s cable pull lands the robot on the teleop
# failsafe, the host loses it, both find each other again.
add_test(NAME scenario.TwoHosts.AFlightAcrossTheLinkLandsOnTheTeleopFailsafeWhenTheCableIsPulled
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/deployment/two_host_flight_test.sh ${CMAKE_BINARY_DIR}/bin
          ${CMAKE_SOURCE_DIR} 142)
set_tests_properties(scenario.TwoHosts.AFlightAcrossTheLinkLandsOnTheTeleopFailsafeWhenTheCableIsPulled
  PROPERTIES LABELS scenario RUN_SERIAL TRUE TIMEOUT 280 SKIP_RETURN_CODE 77)

# Recording and replay through the CLI (delta record / --info / replay, scenario --record), and
# the recordings read by an independent MCAP reader (Node, skipped with the reason when the npm
# packages of tests/recording/mcap_check are not installed). Lockstep runs: load does not change
# them. Own domain ids, outside the 1..100 the gtests reserve.
add_test(NAME component.Recording.RecordInfoReplayAndBadInputThroughTheCli
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/recording/record_replay_cli_test.sh ${CMAKE_BINARY_DIR}/bin
          ${CMAKE_SOURCE_DIR} 143)
set_tests_properties(component.Recording.RecordInfoReplayAndBadInputThroughTheCli
  PROPERTIES LABELS component TIMEOUT 180)
add_test(NAME component.Recording.AnIndependentReaderDecodesEveryRecordedType
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/recording/independent_reader_test.sh ${CMAKE_BINARY_DIR}/bin
          ${CMAKE_SOURCE_DIR} 144)
set_tests_properties(component.Recording.AnIndependentReaderDecodesEveryRecordedType
  PROPERTIES LABELS component TIMEOUT 180 SKIP_RETURN_CODE 77)

# DDS Security on loopback (no root): the operator flies the SIL twin with its identity; no
# security, another CA's certificate and the onboard identity (no grant) are refused; latency and
# first-sample overhead against the same run without security. Real time: alone on the machine.
add_test(NAME scenario.Security.TheOperatorFliesAndParticipantsWithoutAGrantAreRefused
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/deployment/secure_flight_test.sh ${CMAKE_BINARY_DIR}/bin
          ${CMAKE_SOURCE_DIR} 145)
set_tests_properties(scenario.Security.TheOperatorFliesAndParticipantsWithoutAGrantAreRefused
  PROPERTIES LABELS scenario RUN_SERIAL TRUE TIMEOUT 180)

# delta_add_gtest(<name> LABEL unit|component|scenario SOURCES ... LIBS ... [TIMEOUT s])
# Every test binary links delta_test_support, which reserves a DDS domain id per test process,
# so that ctest can run the individual tests (registered one by one) in parallel.
include(GoogleTest)
function(delta_add_gtest name)
  cmake_parse_arguments(T "" "LABEL;TIMEOUT" "SOURCES;LIBS" ${ARGN})
  if(NOT T_LABEL)
    message(FATAL_ERROR "delta_add_gtest(${name}): LABEL is required")
  endif()
  if(NOT T_TIMEOUT)
    set(T_TIMEOUT 120)
  endif()
  add_executable(${name} ${T_SOURCES})
  target_link_libraries(${name} PRIVATE delta_test_support ${T_LIBS})
  # Scenario tests fly the real-time SIL twin: alone on the machine, so that a parallel build or
  # test does not starve its 1 kHz physics and turn a timing margin into a failure.
  set(serial "")
  if(T_LABEL STREQUAL "scenario")
    set(serial RUN_SERIAL TRUE)
  endif()
  gtest_discover_tests(${name}
    TEST_PREFIX "${T_LABEL}."
    PROPERTIES LABELS ${T_LABEL} TIMEOUT ${T_TIMEOUT} ${serial}
      ENVIRONMENT "DELTA_BIN_DIR=${CMAKE_BINARY_DIR}/bin;DELTA_SOURCE_DIR=${CMAKE_SOURCE_DIR}"
    DISCOVERY_TIMEOUT 30)
endfunction()

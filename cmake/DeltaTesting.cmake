# delta_add_gtest(<name> LABEL unit|component|scenario SOURCES ... LIBS ...)
# Every test binary links delta_test_support, whose main() reserves a DDS
# domain id for the process, so tests run in parallel without crosstalk.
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
  add_test(NAME ${name} COMMAND ${name})
  set_tests_properties(${name} PROPERTIES LABELS ${T_LABEL} TIMEOUT ${T_TIMEOUT}
    ENVIRONMENT "DELTA_BIN_DIR=${CMAKE_BINARY_DIR}/bin;DELTA_SOURCE_DIR=${CMAKE_SOURCE_DIR}")
endfunction()

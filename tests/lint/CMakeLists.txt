# Lint as tests: the libraries' purity (no runtime, DDS or clock under components/lib/).
find_package(Python3 REQUIRED COMPONENTS Interpreter)
add_test(NAME unit.LintLibraryPurity COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/check_library_purity.py ${CMAKE_SOURCE_DIR})
add_test(NAME unit.LintLibraryPurityFindsPlantedViolations COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/check_library_purity.py --self-test)
set_tests_properties(unit.LintLibraryPurity unit.LintLibraryPurityFindsPlantedViolations PROPERTIES LABELS unit TIMEOUT 60)


# Lint as tests: the libraries' purity (no runtime, DDS or clock under components/lib/) and the format.
find_package(Python3 REQUIRED COMPONENTS Interpreter)
add_test(NAME unit.LintLibraryPurity COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/check_library_purity.py ${CMAKE_SOURCE_DIR})
add_test(NAME unit.LintLibraryPurityFindsPlantedViolations COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/check_library_purity.py --self-test)
set_tests_properties(unit.LintLibraryPurity unit.LintLibraryPurityFindsPlantedViolations PROPERTIES LABELS unit TIMEOUT 60)


# The format check (clang-format from Debian; .clang-format at the top of the tree).
find_program(DELTA_CLANG_FORMAT NAMES clang-format-14 clang-format REQUIRED)
add_test(NAME unit.LintFormat COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/check_format.sh ${CMAKE_SOURCE_DIR} ${DELTA_CLANG_FORMAT})
set_tests_properties(unit.LintFormat PROPERTIES LABELS unit TIMEOUT 120)

# No function over ~80 lines outside the numerical kernels the script lists.
add_test(NAME unit.LintFunctionLength COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/check_function_length.py ${CMAKE_SOURCE_DIR})
add_test(NAME unit.LintFunctionLengthFindsAPlantedOne COMMAND ${Python3_EXECUTABLE} ${CMAKE_CURRENT_SOURCE_DIR}/check_function_length.py --self-test)
set_tests_properties(unit.LintFunctionLength unit.LintFunctionLengthFindsAPlantedOne PROPERTIES LABELS unit TIMEOUT 60)

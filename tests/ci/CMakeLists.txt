# The CI examples in docs/ci/: YAML that parses, running commands that exist.
add_test(NAME CiExamples.CommandsExist
         COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/ci_examples_test.py
                 ${PROJECT_SOURCE_DIR} ${CMAKE_BINARY_DIR})
set_tests_properties(CiExamples.CommandsExist PROPERTIES SKIP_RETURN_CODE 77)

# The project's C++ files as clang-format formats them, every line within the limit.
add_test(NAME CiFormat.ProjectFilesAreClangFormatted
         COMMAND /usr/bin/python3 ${PROJECT_SOURCE_DIR}/.ci/check_format.py ${PROJECT_SOURCE_DIR})

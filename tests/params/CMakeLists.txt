# Parameter-file tests: every file in params/ validates; bad input gives its
# one-line message and exit code 2.
include(${CMAKE_CURRENT_SOURCE_DIR}/param_tests.cmake)

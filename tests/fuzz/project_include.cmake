# Hooked into the top-level project by the fuzz preset (CMAKE_PROJECT_leeway_INCLUDE): reads
# tests/fuzz/CMakeLists.txt once the top-level CMakeLists.txt has been read (so leeway::leeway
# exists), without an option in the top-level file. Deferred calls run in the order written (a
# deferred call may include a file, not add a subdirectory) and expand their arguments only when
# they run, hence EVAL CODE to fix the path now.
cmake_language(DEFER DIRECTORY ${CMAKE_SOURCE_DIR} CALL enable_testing)
cmake_language(EVAL CODE
  "cmake_language(DEFER DIRECTORY [[${CMAKE_SOURCE_DIR}]] CALL include [[${CMAKE_CURRENT_LIST_DIR}/CMakeLists.txt]])")

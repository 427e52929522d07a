# Writes the include directories a consumer of the installed leeway package compiles with
# (leeway's, then Eigen's) to OUT, one per line: the snippet test compiles against exactly these.
cmake_minimum_required(VERSION 3.21)
project(leeway_snippet_probe LANGUAGES CXX)
find_package(leeway CONFIG REQUIRED)
file(GENERATE OUTPUT "${OUT}" CONTENT
  "$<JOIN:$<TARGET_PROPERTY:leeway::leeway,INTERFACE_INCLUDE_DIRECTORIES>,\n>\n--\n$<JOIN:$<TARGET_PROPERTY:Eigen3::Eigen,INTERFACE_INCLUDE_DIRECTORIES>,\n>\n")

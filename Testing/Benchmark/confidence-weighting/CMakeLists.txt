# An outside project against the installed URAFT (run.sh builds it): the respiratory signal weighted by the field
# confidence against the plain one. Not part of the build: it answers one question, whether to weight.
cmake_minimum_required(VERSION 3.25)
project(ConfidenceWeighting LANGUAGES C CXX)
set(CMAKE_CXX_STANDARD 17)
find_package(URAFT 0.1 REQUIRED)
add_executable(ConfidenceWeighting ConfidenceWeighting.cxx)
target_link_libraries(ConfidenceWeighting PRIVATE URAFT::Compensation)

# An outside project built against an installed URAFT: the ten lines a user writes to put
# itk::URAFTImageRegistrationFilter in an ITK pipeline.
cmake_minimum_required(VERSION 3.25)
project(RegisterFrames LANGUAGES C CXX)
set(CMAKE_CXX_STANDARD 17)

find_package(URAFT 0.1 REQUIRED)
add_executable(RegisterFrames RegisterFrames.cxx)
target_link_libraries(RegisterFrames PRIVATE URAFT::Registration)
install(TARGETS RegisterFrames)

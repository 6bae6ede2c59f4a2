cmake_minimum_required(VERSION 3.25)

project(URAFT
  VERSION 0.1.0
  DESCRIPTION "Unsupervised RAFT deformable registration and respiratory motion compensation for 2D ultrasound"
  LANGUAGES C CXX)  # C is required by ITK's HDF5 probe

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/bin)
set(CMAKE_LIBRARY_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/lib)
set(CMAKE_ARCHIVE_OUTPUT_DIRECTORY ${PROJECT_BINARY_DIR}/lib)

include(GNUInstallDirs)
include(CTest)

# Shared data (real recordings) used by tests labelled SharedData; those tests skip when it is absent.
set(URAFT_SHARED_DATA_DIR "${PROJECT_SOURCE_DIR}/../shared/data" CACHE PATH "Folder holding the PLUS sample recordings")

# Network-only: the network, its training and URAFTTrain on LibTorch alone, for GPU servers that have PyTorch but
# no ITK, VTK or OpenCV; it trains on a data set that a full build's URAFTTrain --exportDataset wrote.
option(URAFT_NETWORK_ONLY "Build only the network library and a trainer that reads an exported data set" OFF)

# ---- Dependencies (Debian 12 packages; see Resources/Scripts/install-dependencies.sh). Any LibTorch works, Debian's
# or a PyTorch installation's (-DCMAKE_PREFIX_PATH=$(python3 -c 'import torch; print(torch.utils.cmake_prefix_path)')).
find_package(Torch REQUIRED)
find_package(pugixml REQUIRED)
find_package(Threads REQUIRED)
if(BUILD_TESTING)
  if(URAFT_NETWORK_ONLY)
    find_package(GTest QUIET)
    if(NOT GTest_FOUND)
      message(STATUS "URAFT: no GoogleTest, so the network-only build has no tests")
      set(BUILD_TESTING OFF)
    endif()
  else()
    find_package(GTest REQUIRED)
  endif()
  if(BUILD_TESTING)
    include(GoogleTest)
  endif()
endif()
if(NOT URAFT_NETWORK_ONLY)
  set(URAFT_ITK_COMPONENTS
    ITKCommon ITKIOImageBase ITKIOMeta ITKIONRRD ITKIONIFTI ITKIOPNG ITKIOJPEG ITKIOGDCM ITKIOTransformBase
    ITKIOTransformHDF5 ITKIOTransformInsightLegacy ITKImageGrid ITKImageFunction ITKImageIntensity ITKImageFilterBase
    ITKDisplacementField ITKPDEDeformableRegistration ITKImageCompare ITKSmoothing ITKTransform ITKStatistics
    ITKThresholding ITKImageFeature ITKTestKernel)
  find_package(ITK 5.2 REQUIRED COMPONENTS ${URAFT_ITK_COMPONENTS})
  include(${ITK_USE_FILE})
  # As system headers, so the project's warnings stay about the project's code.
  include_directories(SYSTEM ${ITK_INCLUDE_DIRS})
  set(URAFT_VTK_COMPONENTS
    CommonCore CommonDataModel CommonExecutionModel CommonMath CommonTransforms FiltersGeneral FiltersHybrid ImagingCore IOImage)
  find_package(VTK 9.1 REQUIRED COMPONENTS ${URAFT_VTK_COMPONENTS})
  find_package(OpenMP REQUIRED) # LibTorch's CPU threads; OpenCV's parallel loops are run on them
  find_package(OpenCV 4 REQUIRED COMPONENTS core imgproc video videoio)
  find_package(Eigen3 3.4 REQUIRED NO_MODULE)
  find_package(benchmark QUIET)
endif()

# LibTorch allocates and frees a large tensor for nearly every operation; glibc returns those blocks to the system
# and page-faults them back in, which made an encoder pass 4x slower. jemalloc, configured to keep them
# (Libs/Common/src/uraftJemallocConfiguration.cxx), reuses them. Off for sanitizer builds, whose allocator must stay
# the sanitizer's.
if(URAFT_NETWORK_ONLY)
  set(uraft_jemalloc_default OFF) # a GPU server's PyTorch brings its own allocators
else()
  set(uraft_jemalloc_default ON)
endif()
option(URAFT_USE_JEMALLOC "Link the executables with jemalloc (Debian libjemalloc-dev)" ${uraft_jemalloc_default})
if(URAFT_USE_JEMALLOC)
  find_library(URAFT_JEMALLOC_LIBRARY NAMES jemalloc)
  if(NOT URAFT_JEMALLOC_LIBRARY)
    message(FATAL_ERROR "jemalloc not found: install libjemalloc-dev or configure with -DURAFT_USE_JEMALLOC=OFF")
  endif()
endif()

# ---- Project-wide helpers
option(URAFT_WARNINGS_AS_ERRORS "Treat compiler warnings as errors" OFF)

# Warnings for the project's own targets (dependencies' headers are included as system headers).
function(uraft_target_warnings target)
  target_compile_options(${target} PRIVATE -Wall -Wextra -Wpedantic -Wno-unused-parameter)
  if(URAFT_WARNINGS_AS_ERRORS)
    target_compile_options(${target} PRIVATE -Werror)
  endif()
endfunction()

# Links an executable with the project's allocator (see URAFT_USE_JEMALLOC) and its warnings.
function(uraft_executable_defaults target)
  uraft_target_warnings(${target})
  if(URAFT_USE_JEMALLOC)
    # --no-as-needed: jemalloc must be loaded to replace malloc even where no symbol is named directly.
    target_link_libraries(${target} PRIVATE "-Wl,--push-state,--no-as-needed" "${URAFT_JEMALLOC_LIBRARY}" "-Wl,--pop-state")
    # Its settings, exported so that jemalloc finds them in place of its own default.
    target_sources(${target} PRIVATE "${PROJECT_SOURCE_DIR}/Libs/Common/src/uraftJemallocConfiguration.cxx")
    target_link_options(${target} PRIVATE "-Wl,--export-dynamic-symbol=malloc_conf")
  endif()
endfunction()

# Embeds a module's XML description as a C++ string constant <name>XML in <name>XMLDescription.h, and copies
# the XML next to the executable, where Slicer-like hosts look for it.
function(uraft_add_cli_module name)
  cmake_parse_arguments(ARG "" "" "SOURCES;LIBRARIES" ${ARGN})
  set(xml "${CMAKE_CURRENT_SOURCE_DIR}/${name}.xml")
  set(header "${CMAKE_CURRENT_BINARY_DIR}/${name}XMLDescription.h")
  add_custom_command(OUTPUT "${header}"
    COMMAND ${CMAKE_COMMAND} -DXML=${xml} -DHEADER=${header} -DNAME=${name}
            -P "${PROJECT_SOURCE_DIR}/Libs/CommandLine/EmbedModuleDescription.cmake"
    DEPENDS "${xml}" "${PROJECT_SOURCE_DIR}/Libs/CommandLine/EmbedModuleDescription.cmake"
    COMMENT "Embedding ${name}.xml")
  add_executable(${name} ${name}.cxx ${ARG_SOURCES} "${header}")
  target_include_directories(${name} PRIVATE "${CMAKE_CURRENT_BINARY_DIR}")
  target_link_libraries(${name} PRIVATE URAFTCommandLine ${ARG_LIBRARIES})
  uraft_executable_defaults(${name})
  add_custom_command(TARGET ${name} POST_BUILD
    COMMAND ${CMAKE_COMMAND} -E copy_if_different "${xml}" "$<TARGET_FILE_DIR:${name}>/${name}.xml")
  install(TARGETS ${name} RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
  install(FILES "${xml}" DESTINATION ${CMAKE_INSTALL_BINDIR})
endfunction()

# A GoogleTest executable whose tests are registered one by one with CTest. SERIAL: its tests measure real time
# (frames dropped at a stream's rate) and run alone, never beside other tests.
function(uraft_add_gtest name)
  cmake_parse_arguments(ARG "SERIAL" "" "SOURCES;LIBRARIES;LABELS" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  target_link_libraries(${name} PRIVATE ${ARG_LIBRARIES} GTest::gtest GTest::gtest_main)
  target_compile_definitions(${name} PRIVATE
    URAFT_BINARY_DIR="${PROJECT_BINARY_DIR}" URAFT_SOURCE_DIR="${PROJECT_SOURCE_DIR}"
    URAFT_SHARED_DATA_DIR="${URAFT_SHARED_DATA_DIR}")
  uraft_executable_defaults(${name})
  set(labels ${ARG_LABELS})
  if(NOT labels)
    set(labels unit)
  endif()
  set(serial)
  if(ARG_SERIAL)
    set(serial RUN_SERIAL TRUE)
  endif()
  gtest_discover_tests(${name}
    WORKING_DIRECTORY "${CMAKE_CURRENT_BINARY_DIR}"
    DISCOVERY_MODE PRE_TEST
    PROPERTIES LABELS "${labels}" SKIP_REGULAR_EXPRESSION "\\[  SKIPPED \\]" ${serial})
endfunction()

add_subdirectory(Libs)
add_subdirectory(Modules)
if(NOT URAFT_NETWORK_ONLY)
  include(CMake/URAFTPackage.cmake)
  if(BUILD_TESTING)
    add_subdirectory(Testing)
  endif()
  add_subdirectory(Resources)
endif()
include(CMake/URAFTTorchPrecompiledHeader.cmake)
uraft_precompile_torch_headers()

# URAFTBenchmark: accuracy, speed and memory of U-RAFT and the classical baselines on data with exact ground truth.
# URAFTStreamingBenchmark: peak memory of the compensation module against the length of the sequence.
# URAFTMicroBenchmarks: Google Benchmark timings of the network's parts and of the refinements of its field (when
# Google Benchmark is installed).
find_package(OpenCV 4 REQUIRED COMPONENTS core imgproc imgcodecs video)

set(URAFTBenchmark_LIBRARIES
  URAFTModuleSettings URAFTRegistrationLib URAFTSimulation URAFTMetrics URAFTCommon URAFTNetwork URAFTPlotting
  opencv_core opencv_imgproc opencv_imgcodecs opencv_video)
if(TARGET URAFTCompensation)
  list(APPEND URAFTBenchmark_LIBRARIES URAFTCompensation)
endif()
uraft_add_cli_module(URAFTBenchmark
  SOURCES uraftBenchmarkData.cxx uraftBenchmarkMethods.cxx uraftBenchmarkReport.cxx
  LIBRARIES ${URAFTBenchmark_LIBRARIES})
target_compile_definitions(URAFTBenchmark PRIVATE URAFT_SHARED_DATA_DIR="${URAFT_SHARED_DATA_DIR}")
if(TARGET URAFTCompensation)
  # Respiration rate by the compensation library's spectrum (FFT peak with interpolation).
  target_compile_definitions(URAFTBenchmark PRIVATE URAFT_BENCHMARK_HAVE_COMPENSATION)
endif()

# Smoke test on tiny settings: the report files are written and name every selected method. No timing is checked.
add_test(NAME URAFTBenchmarkSmoke
  COMMAND ${CMAKE_COMMAND}
    -DBENCHMARK=$<TARGET_FILE:URAFTBenchmark>
    -DOUTPUT=${CMAKE_CURRENT_BINARY_DIR}/smoke
    -P ${CMAKE_CURRENT_SOURCE_DIR}/RunBenchmarkSmokeTest.cmake)
set_tests_properties(URAFTBenchmarkSmoke PROPERTIES LABELS "unit;benchmark" TIMEOUT 600)
# The same on one frame of each shared recording (the data set is skipped with a message when they are absent).
add_test(NAME URAFTBenchmarkRecordingsSmoke
  COMMAND ${CMAKE_COMMAND}
    -DBENCHMARK=$<TARGET_FILE:URAFTBenchmark>
    -DOUTPUT=${CMAKE_CURRENT_BINARY_DIR}/smoke-recordings
    -DDATASETS=recordings
    -DMEMORY=OFF
    "-DEXTRA=--dataDirectory;${URAFT_SHARED_DATA_DIR}"
    -P ${CMAKE_CURRENT_SOURCE_DIR}/RunBenchmarkSmokeTest.cmake)
set_tests_properties(URAFTBenchmarkRecordingsSmoke PROPERTIES LABELS "SharedData;benchmark" TIMEOUT 600
  SKIP_REGULAR_EXPRESSION "Skipped: No recordings")
# The network-accuracy targets on the benchmark's data, against DIS in the same run (model-quality preset).
add_test(NAME URAFTNetworkAcceptance.BenchmarkTargetsAgainstDIS
  COMMAND ${CMAKE_COMMAND}
    -DBENCHMARK=$<TARGET_FILE:URAFTBenchmark>
    -DOUTPUT=${CMAKE_CURRENT_BINARY_DIR}/acceptance
    -DDATA=${URAFT_SHARED_DATA_DIR}
    -P ${CMAKE_CURRENT_SOURCE_DIR}/RunBenchmarkAcceptanceTest.cmake)
set_tests_properties(URAFTNetworkAcceptance.BenchmarkTargetsAgainstDIS PROPERTIES
  LABELS "SharedData;ModelQuality;benchmark" TIMEOUT 600 SKIP_REGULAR_EXPRESSION "Skipped: No recordings")

if(TARGET URAFTCompensation)
  # URAFTStreamingBenchmark: peak memory of RespiratoryMotionCompensation against the sequence's length.
  uraft_add_cli_module(URAFTStreamingBenchmark LIBRARIES URAFTSimulation URAFTCommon URAFTPlotting)
  add_dependencies(URAFTStreamingBenchmark RespiratoryMotionCompensation)
  add_test(NAME URAFTStreamingBenchmarkSmoke
    COMMAND ${CMAKE_COMMAND}
      -DBENCHMARK=$<TARGET_FILE:URAFTStreamingBenchmark>
      -DOUTPUT=${CMAKE_CURRENT_BINARY_DIR}/smoke-streaming
      -P ${CMAKE_CURRENT_SOURCE_DIR}/RunStreamingBenchmarkSmokeTest.cmake)
  set_tests_properties(URAFTStreamingBenchmarkSmoke PROPERTIES LABELS "unit;benchmark" TIMEOUT 300)
endif()

if(benchmark_FOUND)
  add_executable(URAFTMicroBenchmarks URAFTMicroBenchmarks.cxx)
  target_link_libraries(URAFTMicroBenchmarks PRIVATE URAFTNetwork URAFTRegistrationLib URAFTCompensation
    URAFTSimulation benchmark::benchmark opencv_video)
  uraft_executable_defaults(URAFTMicroBenchmarks)
endif()

if(benchmark_FOUND AND URAFT_HAS_C10D_GLOO)
  add_executable(URAFTTrainingBenchmarks URAFTTrainingBenchmarks.cxx)
  target_include_directories(URAFTTrainingBenchmarks PRIVATE ${PROJECT_SOURCE_DIR}/Libs/Training/test)
  target_link_libraries(URAFTTrainingBenchmarks PRIVATE URAFTTraining URAFTNetwork benchmark::benchmark)
  uraft_executable_defaults(URAFTTrainingBenchmarks)
endif()

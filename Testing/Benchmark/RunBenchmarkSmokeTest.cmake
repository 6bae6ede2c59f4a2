# Runs URAFTBenchmark on tiny settings and checks that the Markdown and CSV reports exist and name every selected
# method. Arguments: -DBENCHMARK=<executable> -DOUTPUT=<folder> [-DDATASETS=lung] [-DMEMORY=OFF]
# [-DEXTRA=<;-list of flags>].
if(NOT DEFINED DATASETS)
  set(DATASETS lung)
endif()
set(files benchmark.md benchmark.csv accuracy-vs-time.png)
if(DEFINED MEMORY AND NOT MEMORY)
  list(APPEND EXTRA --memoryCurve=false)
else()
  list(APPEND files memory.csv)
endif()
file(REMOVE_RECURSE "${OUTPUT}")
execute_process(
  COMMAND "${BENCHMARK}" --outputDirectory "${OUTPUT}" --methods demons,dis --datasets ${DATASETS}
          --frames 2 --size 96 --recordingFrames 1 --recordingSize 96 --threads 1 --memoryCurveSizes 64 ${EXTRA}
  RESULT_VARIABLE result
  OUTPUT_VARIABLE output
  ERROR_VARIABLE errors)
message("${output}")
if(NOT result EQUAL 0)
  message(FATAL_ERROR "URAFTBenchmark failed (${result}): ${errors}")
endif()
foreach(file ${files})
  if(NOT EXISTS "${OUTPUT}/${file}")
    message(FATAL_ERROR "URAFTBenchmark did not write ${file}")
  endif()
endforeach()
file(READ "${OUTPUT}/benchmark.md" markdown)
file(READ "${OUTPUT}/benchmark.csv" csv)
foreach(label "Demons (Thirion)" "OpenCV DIS (medium)")
  string(FIND "${markdown}" "| ${label} |" at)
  if(at EQUAL -1)
    message(FATAL_ERROR "benchmark.md does not list ${label}")
  endif()
endforeach()
string(FIND "${output}" "No recordings" skipped)
if(NOT skipped EQUAL -1)
  message("Skipped: No recordings to measure on (the shared data folder is absent)") # CTest reports it as skipped
endif()
foreach(key demons dis)
  if(NOT skipped EQUAL -1)
    break() # no data set to measure on: only the summary rows exist
  endif()
  string(REGEX MATCH "\n${key},[^\n]*,ok," row "${csv}")
  if(NOT row)
    message(FATAL_ERROR "benchmark.csv has no measured row for ${key}")
  endif()
endforeach()
string(FIND "${csv}" "symmetricDemons" other)
if(NOT other EQUAL -1)
  message(FATAL_ERROR "benchmark.csv lists a method that was not selected")
endif()

# Runs URAFTStreamingBenchmark on tiny sequences and checks that it writes its CSV, one row per frame count, and its
# plot. Arguments: -DBENCHMARK=<executable> -DOUTPUT=<folder>. No memory or time is checked.
file(REMOVE_RECURSE "${OUTPUT}")
execute_process(
  COMMAND "${BENCHMARK}" --outputDirectory "${OUTPUT}" --frameCounts 4,16 --frameSize 64,48 --frameRate 8
          --registrationMethod dis --threads 1
  RESULT_VARIABLE result
  OUTPUT_VARIABLE output
  ERROR_VARIABLE errors)
message("${output}")
if(NOT result EQUAL 0)
  message(FATAL_ERROR "URAFTStreamingBenchmark failed (${result}): ${errors}")
endif()
foreach(file sequence-memory.csv sequence-memory.png run-4.log run-16.log)
  if(NOT EXISTS "${OUTPUT}/${file}")
    message(FATAL_ERROR "URAFTStreamingBenchmark did not write ${file}")
  endif()
endforeach()
if(EXISTS "${OUTPUT}/scratch")
  message(FATAL_ERROR "URAFTStreamingBenchmark left its sequences behind")
endif()
file(STRINGS "${OUTPUT}/sequence-memory.csv" rows)
list(LENGTH rows count)
if(NOT count EQUAL 3)
  message(FATAL_ERROR "sequence-memory.csv has ${count} lines, not a header and two rows")
endif()
list(GET rows 2 last)
if(NOT last MATCHES "^16,")
  message(FATAL_ERROR "the last row of sequence-memory.csv is not the 16-frame run: ${last}")
endif()

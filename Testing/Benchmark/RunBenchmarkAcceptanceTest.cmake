# Issue targets on the benchmark's data (the simulated tissues and the shared recordings), U-RAFT small against DIS
# in one run: the network alone (--fieldRefinement none) has a mean EPE no higher than DIS's and is nowhere more than
# 10 % above DIS's; the default pipeline's mean EPE is at most 0.75 times DIS's. Skipped without the recordings.
# Arguments: -DBENCHMARK=<executable> -DOUTPUT=<folder> -DDATA=<shared data folder>.
if(NOT EXISTS "${DATA}/NwirePhantomFreehand.igs.mha")
  message("Skipped: No recordings in ${DATA}")
  return()
endif()

# Runs the benchmark into OUTPUT/<name> with these options; sets <name>_<method>_<dataset> to the EPE in
# thousandths of a pixel, and <name>_datasets to the data sets measured.
function(measure name)
  set(folder "${OUTPUT}/${name}")
  file(REMOVE_RECURSE "${folder}")
  file(MAKE_DIRECTORY "${OUTPUT}")
  execute_process(
    COMMAND "${BENCHMARK}" --outputDirectory "${folder}" --dataDirectory "${DATA}" --memoryCurve=false --threads 2
            ${ARGN}
    RESULT_VARIABLE result
    OUTPUT_QUIET
    ERROR_VARIABLE errors)
  if(NOT result EQUAL 0)
    message(FATAL_ERROR "URAFTBenchmark ${ARGN} failed (${result}): ${errors}")
  endif()
  file(STRINGS "${folder}/benchmark.csv" rows)
  set(datasets "")
  foreach(row ${rows})
    # method,label,dataset,source,status,frames,epe_mm,epe_px,...
    if(row MATCHES "^([A-Za-z]+),[^,]*,([^,]+),[^,]*,ok,[^,]*,[^,]*,([0-9]+)\\.([0-9][0-9][0-9])")
      math(EXPR thousandths "${CMAKE_MATCH_3} * 1000 + 1${CMAKE_MATCH_4} - 1000")
      set(${name}_${CMAKE_MATCH_1}_${CMAKE_MATCH_2} ${thousandths} PARENT_SCOPE)
      message("${name}: ${CMAKE_MATCH_1} on ${CMAKE_MATCH_2}, EPE ${CMAKE_MATCH_3}.${CMAKE_MATCH_4} px")
      if(NOT CMAKE_MATCH_2 STREQUAL "all")
        list(APPEND datasets ${CMAKE_MATCH_2})
      endif()
    endif()
  endforeach()
  list(REMOVE_DUPLICATES datasets)
  set(${name}_datasets ${datasets} PARENT_SCOPE)
endfunction()

measure(alone --methods uraftSmall,dis --fieldRefinement none)
list(LENGTH alone_datasets count)
if(count LESS 5)
  message(FATAL_ERROR "expected five data sets, measured: ${alone_datasets}")
endif()
if(alone_uraftSmall_all GREATER alone_dis_all)
  message(FATAL_ERROR "the network alone's mean EPE (${alone_uraftSmall_all}) is above DIS's (${alone_dis_all}), "
                      "in thousandths of a pixel")
endif()
foreach(dataset ${alone_datasets})
  math(EXPR limit "${alone_dis_${dataset}} * 11 / 10")
  if(alone_uraftSmall_${dataset} GREATER limit)
    message(FATAL_ERROR "on ${dataset} the network alone's EPE (${alone_uraftSmall_${dataset}}) is more than 10 % "
                        "above DIS's (${alone_dis_${dataset}}), in thousandths of a pixel")
  endif()
endforeach()

measure(pipeline --methods uraftSmall)
math(EXPR limit "${alone_dis_all} * 3 / 4")
if(pipeline_uraftSmall_all GREATER limit)
  message(FATAL_ERROR "the default pipeline's mean EPE (${pipeline_uraftSmall_all}) is above 0.75 times DIS's "
                      "(${alone_dis_all}), in thousandths of a pixel")
endif()

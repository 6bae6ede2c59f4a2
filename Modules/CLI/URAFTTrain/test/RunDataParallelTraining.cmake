# Two URAFTTrain processes launched as torchrun launches them (MASTER_ADDR, MASTER_PORT, WORLD_SIZE, RANK and
# LOCAL_RANK in the environment) train one model on 127.0.0.1; rank 0 alone writes it and the log. A run whose
# second rank never comes stops with a clear error within --distributedTimeout. Called with -DBIN=<bin> -DOUT=<folder>.
file(REMOVE_RECURSE "${OUT}")
file(MAKE_DIRECTORY "${OUT}")
execute_process(COMMAND "${BIN}/URAFTTrain" --exportDataset "${OUT}/pairs.pt" --exportSimulatedPairs 4
                        --validationPairs 2 --cropSize 64 --seed 5
  RESULT_VARIABLE status ERROR_VARIABLE error OUTPUT_QUIET)
if(NOT status EQUAL 0)
  message(FATAL_ERROR "--exportDataset failed: ${error}")
endif()

string(RANDOM LENGTH 4 ALPHABET 0123456789 offset)
math(EXPR port "20000 + ${offset}")
set(train "${BIN}/URAFTTrain" --dataset "${OUT}/pairs.pt" --outputModel "${OUT}/model.pt" --log "${OUT}/log.csv"
          --cropSize 64 --batchSize 2 --steps 3 --iterations 2 --modelIterations 2 --validationInterval 0 --threads 1
          --distributedTimeout 60)
set(environment MASTER_ADDR=127.0.0.1 MASTER_PORT=${port} WORLD_SIZE=2 LOCAL_RANK=0)
# The two commands of one execute_process run at the same time, as a pipeline: each rank's output goes to files of
# its own, so that no rank writes into a pipe that the other, ending first, has closed (SIGPIPE).
set(own_output sh -c "exec \"$@\" >\"$0.out\" 2>\"$0\"")
execute_process(
  COMMAND ${own_output} "${OUT}/rank0.txt" "${CMAKE_COMMAND}" -E env ${environment} RANK=0 ${train}
  COMMAND ${own_output} "${OUT}/rank1.txt" "${CMAKE_COMMAND}" -E env ${environment} RANK=1 ${train}
  RESULTS_VARIABLE statuses OUTPUT_QUIET)
foreach(rank 0 1)
  file(READ "${OUT}/rank${rank}.txt" error)
  if(NOT statuses STREQUAL "0;0" OR NOT error MATCHES "Rank ${rank} of 2 joined the run")
    message(FATAL_ERROR "the two ranks ended with ${statuses}; rank ${rank} said:\n${error}")
  endif()
endforeach()
file(STRINGS "${OUT}/log.csv" lines)
list(LENGTH lines count)
if(NOT EXISTS "${OUT}/model.pt" OR NOT count EQUAL 4)
  message(FATAL_ERROR "rank 0 must write the model and one log of 3 steps (${count} lines)")
endif()

# A run whose second rank never comes.
math(EXPR port "${port} + 1")
string(TIMESTAMP start "%s")
execute_process(
  COMMAND "${CMAKE_COMMAND}" -E env MASTER_ADDR=127.0.0.1 MASTER_PORT=${port} WORLD_SIZE=2 RANK=0
          "${BIN}/URAFTTrain" --dataset "${OUT}/pairs.pt" --outputModel "${OUT}/alone.pt" --cropSize 64 --steps 3
          --threads 1 --distributedTimeout 2
  RESULT_VARIABLE status ERROR_VARIABLE error OUTPUT_QUIET)
string(TIMESTAMP end "%s")
math(EXPR seconds "${end} - ${start}")
if(status EQUAL 0 OR NOT error MATCHES "could not join the run" OR EXISTS "${OUT}/alone.pt" OR seconds GREATER 30)
  message(FATAL_ERROR "a rank without its peer ended with ${status} after ${seconds} s: ${error}")
endif()
message(STATUS "two ranks trained one model; a lone rank stopped after ${seconds} s: ${error}")

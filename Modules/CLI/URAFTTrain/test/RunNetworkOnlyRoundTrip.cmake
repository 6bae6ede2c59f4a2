# The network-only round trip: the full build exports training pairs (a simulated sequence and simulated pairs),
# the network-only URAFTTrain trains a few steps on them, and the full build compensates the sequence with the
# model it wrote. Called with -DBIN=<full build's bin> -DNETWORK_ONLY_BIN=<network-only bin> -DOUT=<folder>.
include("${CMAKE_CURRENT_LIST_DIR}/../../../../CMake/URAFTRunProgram.cmake")

file(REMOVE_RECURSE "${OUT}")
file(MAKE_DIRECTORY "${OUT}")
run("${BIN}/SimulateRespiratoryUltrasound" --outputSequence "${OUT}/sequence.igs.mha" --numberOfFrames 6
    --size 96,96 --spacing 0.3 --seed 3)
run("${BIN}/URAFTTrain" --exportDataset "${OUT}/pairs.pt" --trainingSequences "${OUT}/sequence.igs.mha"
    --simulatedFraction 0.5 --exportSimulatedPairs 4 --validationPairs 2 --cropSize 64 --seed 5)
if(NOT EXISTS "${OUT}/pairs.pt")
  message(FATAL_ERROR "--exportDataset wrote no data set")
endif()

# The network-only trainer refuses what it cannot read, in one line.
execute_process(COMMAND "${NETWORK_ONLY_BIN}/URAFTTrain" --outputModel "${OUT}/refused.pt"
                        --trainingSequences "${OUT}/sequence.igs.mha"
  RESULT_VARIABLE status ERROR_VARIABLE error OUTPUT_QUIET)
if(status EQUAL 0 OR NOT error MATCHES "network-only build trains on --dataset alone" OR EXISTS "${OUT}/refused.pt")
  message(FATAL_ERROR "the network-only build took --trainingSequences (${status}): ${error}")
endif()

run("${NETWORK_ONLY_BIN}/URAFTTrain" --dataset "${OUT}/pairs.pt" --outputModel "${OUT}/model.pt" --cropSize 64
    --batchSize 2 --steps 3 --iterations 2 --modelIterations 2 --validationInterval 3 --threads 1 --seed 5
    --returnparameterfile "${OUT}/training.txt")
file(STRINGS "${OUT}/training.txt" steps REGEX "^completedSteps = 3")
if(NOT steps)
  message(FATAL_ERROR "the network-only run did not complete its 3 steps")
endif()

run("${BIN}/RespiratoryMotionCompensation" --inputSequence "${OUT}/sequence.igs.mha" --model "${OUT}/model.pt"
    --outputSequence "${OUT}/compensated.igs.mha" --skipResidual --threads 1)
if(NOT EXISTS "${OUT}/compensated.igs.mha")
  message(FATAL_ERROR "the full build wrote no sequence with the network-only model")
endif()
message(STATUS "exported, trained network-only and compensated with its model")

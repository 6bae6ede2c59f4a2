# A fine update trained on simulated breathing and on a sequence's known-motion pairs, then used by the registration of the network alone; settings that
# cannot work are refused before any work. Called with -DBIN=<bin> -DOUT=<folder>.
include("${CMAKE_CURRENT_LIST_DIR}/../../../../CMake/URAFTRunProgram.cmake")

file(REMOVE_RECURSE "${OUT}")
file(MAKE_DIRECTORY "${OUT}")
run("${BIN}/SimulateRespiratoryUltrasound" --outputSequence "${OUT}/sequence.igs.mha" --numberOfFrames 6
    --size 96,96 --spacing 0.3 --seed 3)
run("${BIN}/URAFTTrainFineUpdate" --outputModel "${OUT}/fine.pt" --trainingSequences "${OUT}/sequence.igs.mha"
    --simulatedFraction 0.5 --pairs 4 --validationPairs 1 --pairSize 64 --cropSize 48 --fineIterations 2 --steps 3 --batchSize 2
    --threads 1 --seed 5 --returnparameterfile "${OUT}/training.txt")
file(STRINGS "${OUT}/training.txt" error REGEX "^validationError = [0-9]")
if(NOT error OR NOT EXISTS "${OUT}/fine.pt")
  message(FATAL_ERROR "URAFTTrainFineUpdate wrote no model or no validation error")
endif()

run("${BIN}/RespiratoryMotionCompensation" --inputSequence "${OUT}/sequence.igs.mha" --skipResidual --threads 1
    --model "${OUT}/fine.pt" --fieldRefinement none --outputSequence "${OUT}/compensated.igs.mha"
    --returnparameterfile "${OUT}/compensation.txt")
file(STRINGS "${OUT}/compensation.txt" reduction REGEX "^meanDisplacementBefore = [0-9]")
if(NOT reduction OR NOT EXISTS "${OUT}/compensated.igs.mha")
  message(FATAL_ERROR "the compensation with the fine-updated model reported no displacement or wrote no sequence")
endif()

# Crops larger than the pairs: refused in one line, nothing written.
execute_process(COMMAND "${BIN}/URAFTTrainFineUpdate" --outputModel "${OUT}/refused.pt" --pairSize 64 --cropSize 96
                        --threads 1
  RESULT_VARIABLE status ERROR_VARIABLE message OUTPUT_QUIET)
if(status EQUAL 0 OR NOT message MATCHES "cropSize cannot exceed" OR EXISTS "${OUT}/refused.pt")
  message(FATAL_ERROR "crops larger than the pairs were not refused (${status}): ${message}")
endif()
message(STATUS "trained a fine update and registered with it")

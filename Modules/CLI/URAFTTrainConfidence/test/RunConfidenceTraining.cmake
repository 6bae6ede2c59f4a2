# A confidence model trained on a simulated sequence, its pairs registered in turn by the default dis and auto
# pipelines, then used by the compensation; an unknown refinement, and a file that is not a confidence model, are
# refused before any work. Called with -DBIN=<bin> -DOUT=<folder>.
include("${CMAKE_CURRENT_LIST_DIR}/../../../../CMake/URAFTRunProgram.cmake")

file(REMOVE_RECURSE "${OUT}")
file(MAKE_DIRECTORY "${OUT}")
run("${BIN}/SimulateRespiratoryUltrasound" --outputSequence "${OUT}/sequence.igs.mha" --numberOfFrames 6
    --size 96,96 --spacing 0.3 --seed 3)
run("${BIN}/URAFTTrainConfidence" --trainingSequences "${OUT}/sequence.igs.mha" --outputModel "${OUT}/confidence.pt"
    --pairs 3 --validationPairs 1 --cropSize 64 --steps 3 --batchSize 2 --threads 1 --seed 5
    --returnparameterfile "${OUT}/training.txt")
file(STRINGS "${OUT}/training.txt" loss REGEX "^validationLoss = -?[0-9]")
if(NOT loss OR NOT EXISTS "${OUT}/confidence.pt")
  message(FATAL_ERROR "URAFTTrainConfidence wrote no model or no validation loss")
endif()

run("${BIN}/RespiratoryMotionCompensation" --inputSequence "${OUT}/sequence.igs.mha" --skipResidual --threads 1
    --outputSequence "${OUT}/compensated.igs.mha" --outputConfidenceSequence "${OUT}/confidence.igs.mha"
    --confidenceModel "${OUT}/confidence.pt" --returnparameterfile "${OUT}/compensation.txt")
file(STRINGS "${OUT}/compensation.txt" confidence REGEX "^meanConfidence = 0\\.[0-9]")
if(NOT confidence)
  message(FATAL_ERROR "the compensation gave no mean confidence with the trained confidence model")
endif()

# An unknown refinement is refused in one line before any work.
execute_process(COMMAND "${BIN}/URAFTTrainConfidence" --outputModel "${OUT}/refused.pt" --fieldRefinements dis,elastix
                        --pairs 1 --steps 1 --threads 1
  RESULT_VARIABLE status ERROR_VARIABLE error OUTPUT_QUIET)
if(status EQUAL 0 OR NOT error MATCHES "--fieldRefinements: unknown refinement 'elastix'" OR EXISTS "${OUT}/refused.pt")
  message(FATAL_ERROR "an unknown field refinement was accepted (${status}): ${error}")
endif()

# A U-RAFT registration model is no confidence model: refused in one line, nothing written.
execute_process(COMMAND "${BIN}/RespiratoryMotionCompensation" --inputSequence "${OUT}/sequence.igs.mha"
                        --outputSequence "${OUT}/refused.igs.mha" --outputConfidenceSequence "${OUT}/refused-c.igs.mha"
                        --confidenceModel "${BIN}/../share/URAFT/Models/uraft-small.pt" --threads 1
  RESULT_VARIABLE status ERROR_VARIABLE error OUTPUT_QUIET)
if(status EQUAL 0 OR NOT error MATCHES "is not a U-RAFT confidence model file" OR EXISTS "${OUT}/refused.igs.mha"
   OR EXISTS "${OUT}/refused-c.igs.mha")
  message(FATAL_ERROR "a registration model was taken as a confidence model (${status}): ${error}")
endif()
message(STATUS "trained a confidence model and compensated with it")

# The main job on its embedded default: simulate a breathing lung sequence (30 s at 8 frames/s, 256x256 at
# 0.2 mm, 13.7 breaths/min, out-of-plane decorrelation), compensate it with the shipped U-RAFT model, and write
# the compensated sequence, the per-frame table, the spectrum and the report into OUT.
# Called with -DBIN=<folder of the executables> -DOUT=<output folder>.
function(run)
  execute_process(COMMAND ${ARGN} RESULT_VARIABLE status)
  if(NOT status EQUAL 0)
    list(GET ARGN 0 program)
    get_filename_component(program "${program}" NAME)
    message(FATAL_ERROR "${program} failed (${status})")
  endif()
endfunction()

file(MAKE_DIRECTORY "${OUT}")
message(STATUS "Simulating a breathing lung sequence")
run("${BIN}/SimulateRespiratoryUltrasound"
  --outputSequence "${OUT}/lung.igs.mha"
  --outputDisplacementFieldSequence "${OUT}/lung-true-displacement.mha"
  --tissue lung --numberOfFrames 240 --frameRate 8 --respirationRate 13.7 --amplitude 3
  --size 256,256 --spacing 0.2 --outOfPlane 0.2 --seed 2024
  --returnparameterfile "${OUT}/simulation.txt")

message(STATUS "Compensating respiratory motion with the shipped U-RAFT model")
# The command's defaults: each frame warm-started from the previous one's field, one refinement iteration of the
# network at half resolution, then the model's fine update at full resolution (Docs/Results.md).
run("${BIN}/RespiratoryMotionCompensation"
  --inputSequence "${OUT}/lung.igs.mha"
  --registrationMethod uraft
  --outputSequence "${OUT}/lung-compensated.igs.mha"
  --outputDisplacementFieldSequence "${OUT}/lung-displacement.mha"
  --outputTable "${OUT}/lung-motion.csv"
  --outputSpectrum "${OUT}/lung-spectrum.csv"
  --outputReport "${OUT}/report"
  --returnparameterfile "${OUT}/compensation.txt")

file(READ "${OUT}/simulation.txt" simulation)
file(READ "${OUT}/compensation.txt" compensation)
message(STATUS "Simulated:\n${simulation}")
message(STATUS "Compensation:\n${compensation}")
message(STATUS "Outputs in ${OUT}")

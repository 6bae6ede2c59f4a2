#!/usr/bin/env bash
# Test-time adaptation measured on data the model never saw:
#   Testing/Benchmark/leave-one-out-adaptation.sh <output folder> [adaptation steps, 300] [fine update alone, 1000]
# trains two models from scratch, one on the simulator alone (held out: the recordings of ../shared/data) and one on
# the recordings alone (held out: the simulated lung and liver), each with its fine update on the same data, adapts
# each with RespiratoryMotionCompensation --adaptationSteps on every data set it never saw, and prints
# URAFTBenchmark's mean EPE (px) of the network alone and of the default pipeline (its fine update) before and after,
# and of the pipeline after adapting the fine update alone (--adaptationSteps 0 --fineUpdateAdaptationSteps). Every
# step is skipped when its output exists, so a stopped run continues where it stopped.
set -euo pipefail
root="$(cd "$(dirname "$0")/../.." && pwd)"
bin="$root/build/bin"
data="${URAFT_DATA:-$root/../shared/data}"
out="$(mkdir -p "$1" && cd "$1" && pwd)"
steps="${2:-300}"
fineSteps="${3:-1000}"
recordings=("$data"/*.igs.mha)

# Phase 1 and phase 3 of the shipped model's recipe (Docs/Training.md), shortened, one thread each.
train() { # <name> <URAFTTrain data arguments...>
  local name="$1" dir="$out/$1"
  shift
  mkdir -p "$dir"
  local common=(--variant small --cropSize 96 --batchSize 4 --cyclicLoss=false --threads 1 --validationPairs 8
                --validationInterval 250 --checkpointInterval 250)
  [[ -f "$dir/photometric.pt" ]] || "$bin/URAFTTrain" "$@" "${common[@]}" --outputModel "$dir/photometric.pt" \
    --steps 2000 --iterations 6 --modelIterations 12 --learningRate 4e-4 --smoothnessWeight 0.05 --seed 1 \
    --checkpointDirectory "$dir/checkpoints-photometric" --log "$dir/photometric.csv" --resume > "$dir/photometric.log"
  [[ -f "$dir/$name.pt" ]] || "$bin/URAFTTrain" "$@" "${common[@]}" --initialModel "$dir/photometric.pt" \
    --outputModel "$dir/$name.pt" --steps 800 --iterations 4 --modelIterations 1 --learningRate 2e-4 \
    --smoothnessWeight 0.5 --seed 7 --warpFlowWeight 0.5 --warpPairAmplitude 4 --warpPairSpeckle 0.25 \
    --perturbedStartFraction 0.3 --perturbedStartAmplitude 2 --checkpointDirectory "$dir/checkpoints-warp" \
    --log "$dir/warp.csv" --resume > "$dir/warp.log"
}
# Its fine update (Training.md's command) on the same data, one after the other: two trainings of two threads each
# would share two cores.
fine() { # <name> <URAFTTrainFineUpdate data arguments...>
  local dir="$out/$1"
  [[ -f "$dir/$1-fine.pt" ]] || "$bin/URAFTTrainFineUpdate" --model "$dir/$1.pt" --outputModel "$dir/$1-fine.pt" \
    "${@:2}" --pairs 1000 --validationPairs 40 --steps 8000 --fineIterations 2 --threads 2 --seed 1 > "$dir/fine.log"
}
sequenceArguments=()
for r in "${recordings[@]}"; do sequenceArguments+=(--trainingSequences "$r"); done
train simulator-only --simulatedFraction 1 &
train recordings-only "${sequenceArguments[@]}" --simulatedFraction 0 &
wait
fine simulator-only
fine recordings-only "${sequenceArguments[@]}" --simulatedFraction 0

# The benchmark's simulated sequences (its default seeds and settings), as files to adapt on.
for tissue in lung liver; do
  seed=$([[ $tissue == lung ]] && echo 7001 || echo 7002)
  [[ -f "$out/$tissue.igs.mha" ]] || "$bin/SimulateRespiratoryUltrasound" --tissue "$tissue" --seed "$seed" \
    --numberOfFrames 40 --size 256,256 --spacing 0.2 --frameRate 8 --outOfPlane 0.1 \
    --outputSequence "$out/$tissue.igs.mha" > /dev/null
done

adapt() { # <model> <sequence> <adapted model> <adaptation arguments...>
  [[ -f "$3" ]] || "$bin/RespiratoryMotionCompensation" --inputSequence "$2" --model "$1" "${@:4}" \
    --seed 1 --threads 2 --skipResidual --outputModel "$3" --outputTable "${3%.pt}-table.csv" > "${3%.pt}.log"
}
benchmark() { # <"network pipeline" or one of them> <model> <benchmark data arguments...>: prints each mode's EPE
  local modes="$1" model="$2" folder
  shift 2
  folder="$out/benchmark-$(basename "${model%.pt}")-$(echo "$*" | md5sum | head -c 8)"
  for mode in $modes; do
    local refinement=()
    [[ $mode == network ]] && refinement=(--fieldRefinement none --skipFineUpdate --residualPasses 0)
    [[ -f "$folder-$mode/benchmark.csv" ]] || "$bin/URAFTBenchmark" --outputDirectory "$folder-$mode" --model "$model" \
      --methods uraftSmall --memoryCurve=false --threads 2 "${refinement[@]}" "$@" > "$folder-$mode.log"
  done
  for mode in $modes; do
    awk -F, 'NR > 1 && $1 == "uraftSmall" { printf "%s ", $8; exit }' "$folder-$mode/benchmark.csv"
  done
}

printf '| data set | held out by | network alone, before | after | pipeline, before | after | s |'
printf ' pipeline, fine update alone | s |\n'
printf '| --- | --- | ---: | ---: | ---: | ---: | ---: | ---: | ---: |\n'
row() { # <data set> <model name> <sequence> <benchmark data arguments...>
  local name="$1" model="$out/$2/$2-fine.pt" sequence="$3" adapted="$out/$2/$2-fine-$1.pt"
  local fineOnly="$out/$2/$2-fine-$1-fine-update-alone-$fineSteps.pt"
  shift 3
  local seconds="—" fineSeconds="—" start=$SECONDS # a resumed run's earlier adaptations have no time here
  [[ -f "$adapted" ]] || { adapt "$model" "$sequence" "$adapted" --adaptationSteps "$steps"
                           seconds=$((SECONDS - start)); }
  start=$SECONDS
  [[ -f "$fineOnly" ]] || { adapt "$model" "$sequence" "$fineOnly" --adaptationSteps 0 --fineUpdateAdaptationSteps \
                              "$fineSteps"
                            fineSeconds=$((SECONDS - start)); }
  read -r networkBefore pipelineBefore <<< "$(benchmark "network pipeline" "$model" "$@")"
  read -r networkAfter pipelineAfter <<< "$(benchmark "network pipeline" "$adapted" "$@")"
  read -r pipelineFineOnly <<< "$(benchmark pipeline "$fineOnly" "$@")"
  printf '| %s | %s | %s | %s | %s | %s | %s | %s | %s |\n' "$name" "$(basename "$model")" "$networkBefore" \
    "$networkAfter" "$pipelineBefore" "$pipelineAfter" "$seconds" "$pipelineFineOnly" "$fineSeconds"
}
for tissue in lung liver; do
  row "$tissue" recordings-only "$out/$tissue.igs.mha" --datasets "$tissue"
done
for r in "${recordings[@]}"; do
  name="$(basename "${r%.igs.mha}")"
  mkdir -p "$out/data-$name"
  ln -sf "$r" "$out/data-$name/"
  row "$name" simulator-only "$r" --datasets recordings --dataDirectory "$out/data-$name"
done

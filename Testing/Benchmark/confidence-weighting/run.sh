#!/usr/bin/env bash
# Whether weighting the respiratory signal by the field confidence improves the rate or the spectral peak:
#   Testing/Benchmark/confidence-weighting/run.sh <output folder>
# installs the build into <output folder>/install, builds ConfidenceWeighting against it, simulates lung and liver
# sequences (240 frames at 8 frames/s, out-of-plane motion 0.2, 12, 15 and 18 breaths/min), compensates each with
# RespiratoryMotionCompensation's defaults and its confidence, and prints the rates of the plain and weighted
# signals, then those of the simulator's true fields.
set -euo pipefail
root="$(cd "$(dirname "$0")/../../.." && pwd)"
bin="$root/build/bin"
out="$(mkdir -p "$1" && cd "$1" && pwd)"
cmake --install "$root/build" --prefix "$out/install" > /dev/null
cmake -S "$(dirname "$0")" -B "$out/tool" -G Ninja -DCMAKE_BUILD_TYPE=Release -DCMAKE_PREFIX_PATH="$out/install" \
  > /dev/null
cmake --build "$out/tool" > /dev/null
for tissue in lung liver; do
  for seed in 11 12 13; do
    rate=$((9 + 3 * (seed - 10)))
    name="$tissue-$seed"
    "$bin/SimulateRespiratoryUltrasound" --outputSequence "$out/$name.igs.mha" \
      --outputDisplacementFieldSequence "$out/$name-true.mha" --tissue "$tissue" --numberOfFrames 240 --frameRate 8 \
      --respirationRate "$rate" --amplitude 3 --size 256,256 --spacing 0.2 --outOfPlane 0.2 --seed "$seed" \
      --returnparameterfile "$out/$name-simulation.txt" > /dev/null
    true_rate=$(sed -n 's/^trueRespirationRate = //p' "$out/$name-simulation.txt")
    "$bin/RespiratoryMotionCompensation" --inputSequence "$out/$name.igs.mha" --registrationMethod uraft \
      --skipResidual --outputDisplacementFieldSequence "$out/$name-fields.mha" \
      --outputConfidenceSequence "$out/$name-confidence.mha" > /dev/null
    echo "== $name, true rate $true_rate breaths/min"
    "$out/tool/ConfidenceWeighting" "$out/$name-fields.mha" "$out/$name-confidence.mha" 8 "$true_rate"
    echo "-- the simulator's true fields (the same confidence as weights)"
    "$out/tool/ConfidenceWeighting" "$out/$name-true.mha" "$out/$name-confidence.mha" 8 "$true_rate"
    rm -f "$out/$name.igs.mha" "$out/$name-fields.mha" "$out/$name-true.mha" "$out/$name-confidence.mha"
  done
done

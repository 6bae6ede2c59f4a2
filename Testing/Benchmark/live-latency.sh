#!/usr/bin/env bash
# Latency of LiveRespiratoryMotionCompensation against URAFTReplayServer on loopback:
#   Testing/Benchmark/live-latency.sh <sequence> <frames/s, 0 for the recorded rate> <return file> [port [module options...]]
# prints the module's summary and its return parameters (frames received, processed, dropped; latency p50/p95/p99).
set -euo pipefail
bin="$(dirname "$0")/../../build/bin"
sequence="$1" rate="$2" result="$3" port="${4:-18944}"
shift $(($# < 4 ? $# : 4))
"$bin/URAFTReplayServer" --inputSequence "$sequence" --port "$port" --frameRate "$rate" > "$result.replay.log" 2>&1 &
sleep 3 # the replay server listens before the module connects
"$bin/LiveRespiratoryMotionCompensation" --inputServer "127.0.0.1:$port" --outputPort "$((port + 1))" --threads 2 \
  --returnparameterfile "$result" "$@" | tail -1
wait
cat "$result"

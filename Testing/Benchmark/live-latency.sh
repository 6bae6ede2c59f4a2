#!/usr/bin/env bash
# Latency of LiveRespiratoryMotionCompensation against URAFTReplayServer on loopback:
#   Testing/Benchmark/live-latency.sh <sequence> <frames/s, 0 for the recorded rate> <return file> [port]
# prints the module's summary and its return parameters (frames received, processed, dropped; latency p50/p95/p99).
set -euo pipefail
bin="$(dirname "$0")/../../build/bin"
port="${4:-18944}"
"$bin/URAFTReplayServer" --inputSequence "$1" --port "$port" --frameRate "$2" > "$3.replay.log" 2>&1 &
sleep 3 # the replay server listens before the module connects
"$bin/LiveRespiratoryMotionCompensation" --inputServer "127.0.0.1:$port" --outputPort "$((port + 1))" --threads 2 \
  --returnparameterfile "$3" | tail -1
wait
cat "$3"

#!/usr/bin/env bash
# The run command of the README: installs what is missing, builds Release, and runs the main
# job — `mdplab tour`: three classic problems solved exactly, then learnt by model-free
# learners that are measured against the exact answers (a few seconds on 2 cores).
set -euo pipefail
cd "$(dirname "$0")/.."
scripts/install-deps.sh
scripts/build.sh release
build/release/mdplab tour

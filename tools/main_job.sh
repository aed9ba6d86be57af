#!/usr/bin/env bash
# The main job: evaluate the closure with the built-in model on the paper's mixtures.
# (Grows into DEM campaign -> averaging -> calibration as those parts land.)
set -euo pipefail
build=${1:-build}
"$build/closure/ssdrag-closure" table

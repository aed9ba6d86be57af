#!/usr/bin/env bash
# The main job: the whole ssdrag pipeline on a campaign of DEM cases.
#   DEM (ssdrag-dem run, averaged on the fly: omega per control volume and window)
#   -> calibration (ssdrag-calibrate fit: every registered form, ranked; report with figures)
#   -> the closure evaluated with the fitted model (ssdrag-closure table)
#   -> the paper's figures per run (tools/plot_run.py)
#
#   bash tools/main_job.sh [BUILD_DIR] [CAMPAIGN]
# CAMPAIGN is a directory of case files: data/campaigns/quick (default; ~5 s on 2 cores, a
# demonstration: its windows are too few for a reference model) or data/cases for the paper's full
# 0.2 s cases (~30 s on 2 cores; runs resume where they stopped: rerun the same command).
# Output: out/<campaign>/ (run files, model.toml, report/, figures/). SSDRAG_THREADS sets DEM threads.
set -euo pipefail
cd "$(dirname "$0")/.."
build=${1:-build}
campaign=${2:-data/campaigns/quick}
name=$(basename "$campaign")
out=out/$name
threads=${SSDRAG_THREADS:-$(nproc)}
mkdir -p "$out"

shopt -s nullglob
cases=("$campaign"/*.toml)
[ "$name" = cases ] && cases=("$campaign"/paper_db*.toml)
((${#cases[@]})) || { echo "main job: no case files in $campaign" >&2; exit 2; }

runs=()
for case in "${cases[@]}"; do
  run=$out/$(basename "$case" .toml).h5
  if [ -f "$run" ] && [ "$run" -nt "$case" ]; then
    echo "== $case: $run is up to date"
  else
    echo "== DEM: $case -> $run ($threads threads)"
    "$build/dem/ssdrag-dem" run "$case" -o "$run" --threads "$threads" --resume --progress plain
  fi
  "$build/dem/ssdrag-dem" average "$run" | sed 's/^/   /'
  runs+=("$run")
done

echo "== calibration: ${#runs[@]} run files -> $out/model.toml"
"$build/calibrate/ssdrag-calibrate" fit "${runs[@]}" -o "$out/model.toml" --report "$out/report" \
  --models-dir "$out/models" --seed 1 --sem-floor 0.05

echo "== the closure with the fitted model ($out/model.toml)"
"$build/closure/ssdrag-closure" table --model "$out/model.toml"

if /usr/bin/python3 -c "import h5py, matplotlib" 2>/dev/null; then
  /usr/bin/python3 tools/plot_run.py "${runs[@]}" -o "$out/figures" > /dev/null
  echo "== figures: $out/figures (per run: Figs. 3, 4, 5, 6, 9 of the paper), report: $out/report/summary.md"
fi

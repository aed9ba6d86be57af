#!/usr/bin/env bash
# The main job: the whole ssdrag pipeline on a campaign of DEM cases.
#   DEM (ssdrag-dem run, averaged on the fly: omega per control volume and window)
#   -> calibration (ssdrag-calibrate fit: every registered form, ranked; report with figures)
#   -> the closure evaluated with the fitted model (ssdrag-closure table)
#   -> the paper's figures per run (tools/plot_run.py)
#
#   bash tools/main_job.sh [BUILD_DIR] [CAMPAIGN] [OUT_DIR]
# CAMPAIGN is a directory of case files: data/campaigns/reference (default: the fifteen full 0.2 s cases the
# built-in default model was fitted to, 1½–2½ min on 2 cores; the fit is compared with the built-in default
# at the end), data/campaigns/quick (~5 s, a demonstration: too few windows for a reference model),
# data/campaigns/narrow (section 3.4: streams narrower than the CVs, 15-35 s), data/campaigns/dense (stream
# fractions 0.35 and 0.45, ~8 min), data/campaigns/materials (other restitution, friction, stiffness, density, ~45 s) or
# data/cases for the paper's three full cases. Runs resume where they stopped: rerun the same command.
# Relative BUILD_DIR, CAMPAIGN and OUT_DIR are taken from where the command is given, else (if nothing is
# there) from the repository root.
# Output: OUT_DIR, default out/<campaign>/ in the repository for its own campaigns, in the directory the command
# is given from for any other (run files, model.toml, report/, figures/). The DEM runs of a campaign run
# side by side, the longest expected first (tools/order_runs.py): SSDRAG_JOBS runs at once (default: as many
# as cores, at most the runs to do), each with SSDRAG_THREADS threads (default: cores / jobs); with more than
# one job each run's progress goes to OUT_DIR/<case>.log.
set -euo pipefail
caller=$PWD
cd "$(dirname "$0")/.."
from_caller() {  # PATH: as given if absolute or if it exists from the caller's directory, else from here
  case "$1" in
    /*) echo "$1" ;;
    *) if [ -e "$caller/$1" ] && [ "$caller" != "$PWD" ]; then echo "$caller/$1"; else echo "$1"; fi ;;
  esac
}
build=build campaign=data/campaigns/reference  # the defaults are the repository's
if [ -n "${1:-}" ]; then build=$(from_caller "$1"); fi
if [ -n "${2:-}" ]; then campaign=$(from_caller "$2"); fi
campaign=${campaign%/}
name=$(basename "$campaign")
[ -d "$campaign" ] || { echo "main job: $campaign: no such campaign directory" >&2; exit 2; }
repo=$(pwd -P)
campaign_path=$(realpath "$campaign")
# The repository's own campaigns write into its out/; a user's campaign elsewhere next to where the command is
# given, so that the repository is not written into and two campaigns of one name do not meet.
case "$campaign_path/" in
  "$repo"/*) out=out/$name ;;
  *) out=$caller/out/$name ;;
esac
if [ -n "${3:-}" ]; then
  case "$3" in /*) out=$3 ;; *) out=$caller/$3 ;; esac  # a new output directory: from the caller's directory
fi

shopt -s nullglob
cases=()
for f in "$campaign"/*.toml; do [ "$(basename "$f")" = fit.toml ] || cases+=("$f"); done
[ "$campaign_path" = "$repo/data/cases" ] && cases=("$campaign"/paper_db*.toml)
# The campaign's fit options (ssdrag-calibrate's fit spec) live with it in fit.toml; without one, those of
# data/campaigns/reference/fit.toml: seed 1, each sem raised to at least 5 % of its omega, CVs as wide as the
# stream or wider excluded. `selection` (which points, with which errors) serves the fit and the report alike.
selection=(--sem-floor 0.05 --max-edge-over-stream-width 0.9)
fit_options=(--seed 1 "${selection[@]}")
if [ -f "$campaign/fit.toml" ]; then
  selection=(--spec "$campaign/fit.toml")
  fit_options=("${selection[@]}")
fi
((${#cases[@]})) || { echo "main job: no case files in $campaign" >&2; exit 2; }
mkdir -p "$out"

runs=() todo=()
for case in "${cases[@]}"; do
  run=$out/$(basename "$case" .toml).h5
  runs+=("$run")
  if [ -f "$run" ] && [ "$run" -nt "$case" ]; then
    echo "== $case: $run is up to date"
  else
    todo+=("$case")
  fi
done

# Every case to run is checked first: a bad key stops the job before any run starts, naming file and key.
# The checks place each stream (up to ~3 s for a dense one), so they run side by side, one per core.
if ((${#todo[@]})); then
  printf '%s\0' "${todo[@]}" | xargs -0 -n 1 -P "$(nproc)" "$build/dem/ssdrag-dem" check > /dev/null ||
    { echo "main job: fix the case file(s) above; nothing was run" >&2; exit 2; }
fi
# Longest expected run first (tools/order_runs.py), so that it does not run alone at the end.
# Without python3 (or if it fails) the runs keep the file-name order.
if ((${#todo[@]} > 1)) && ordered=$(python3 tools/order_runs.py "${todo[@]}" 2>/dev/null); then
  mapfile -t reordered <<< "$ordered"
  ((${#reordered[@]} == ${#todo[@]})) && todo=("${reordered[@]}")
fi

cores=$(nproc)
auto_parallel=$(( ${#todo[@]} < cores ? ${#todo[@]} : cores ))
parallel=${SSDRAG_JOBS:-$(( auto_parallel > 0 ? auto_parallel : 1 ))}
threads=${SSDRAG_THREADS:-$(( cores / (parallel > 0 ? parallel : 1) > 0 ? cores / (parallel > 0 ? parallel : 1) : 1 ))}
[[ $parallel =~ ^[1-9][0-9]*$ ]] || { echo "main job: SSDRAG_JOBS = '$parallel': a positive integer, please" >&2; exit 2; }
[[ $threads =~ ^[1-9][0-9]*$ ]] || { echo "main job: SSDRAG_THREADS = '$threads': a positive integer, please" >&2; exit 2; }

dem_run() {  # CASE: one DEM run into OUT_DIR/<case>.h5, resumable (exec: the job's pid is the run's)
  exec "$build/dem/ssdrag-dem" run "$1" -o "$out/$(basename "$1" .toml).h5" --threads "$threads" --resume \
    --progress plain
}

if ((${#todo[@]})); then
  echo "== DEM: ${#todo[@]} run(s), $parallel at a time, $threads thread(s) each"
  declare -A case_of=()
  running=0 failed=0
  # Stopped, interrupted or hung up: the runs stop too (SIGTERM makes each write its checkpoint), then rerun.
  stop_runs() {
    echo "main job: stopped; the runs write checkpoints: rerun the same command to resume" >&2
    local pids
    pids=$(jobs -rp)
    [ -z "$pids" ] || kill -TERM $pids 2>/dev/null || true
    wait || true
    exit "$1"
  }
  trap 'stop_runs 130' INT
  trap 'stop_runs 143' TERM
  trap 'stop_runs 129' HUP
  # Waits for one run (each started run is waited for exactly once: its status is never lost).
  reap() {
    local pid="" rc=0
    wait -n -p pid || rc=$?
    running=$((running - 1))
    local case=${case_of[${pid:-none}]:-"(unknown run)"}
    if ((rc == 0)); then
      echo "   finished: $case"
    else
      local where=""
      ((parallel == 1)) || where=", see $out/$(basename "$case" .toml).log"
      echo "main job: DEM run $case failed (exit $rc)$where" >&2
      failed=1
    fi
  }
  for case in "${todo[@]}"; do
    ((running < parallel)) || reap
    log=$out/$(basename "$case" .toml).log
    if ((parallel == 1)); then
      echo "== DEM: $case"
      dem_run "$case" &  # in the background even alone, so that the traps above can stop it
    else
      echo "   started: $case (log: $log)"
      dem_run "$case" >> "$log" 2>&1 &  # appended: a resumed run keeps the story
    fi
    case_of[$!]=$case
    running=$((running + 1))
  done
  while ((running > 0)); do reap; done
  trap - INT TERM HUP
  ((failed == 0)) || { echo "main job: nothing was averaged or fitted: fix the failed run(s) and rerun" >&2; exit 1; }
fi

for run in "${runs[@]}"; do
  echo "== averages: $run"
  "$build/dem/ssdrag-dem" average "$run" | sed 's/^/   /'
done

# The run files of this campaign's fit, one per line (relative paths from the repository root), for
# tools/combined_fit.sh: not every *.h5 in OUT_DIR is one (a case since removed leaves its run there).
printf '%s\n' "${runs[@]}" > "$out/runs.txt.tmp" && mv "$out/runs.txt.tmp" "$out/runs.txt"
echo "== calibration: ${#runs[@]} run files -> $out/model.toml"
"$build/calibrate/ssdrag-calibrate" fit "${runs[@]}" -o "$out/model.toml" --report "$out/report" \
  --models-dir "$out/models" "${fit_options[@]}" --campaign "$name"

if [ "$campaign_path" = "$repo/data/campaigns/reference" ]; then
  echo "== the fit against the model built into the closure (data/models/default.toml)"
  python3 tools/default_model.py compare "$out" | sed 's/^/   /' || echo "   (to build this fit in: python3 tools/default_model.py install $out, then rebuild)"
else
  # The models built into this build's closure library, as the library itself gives them: the default
  # (data/models/default.toml unless the build was configured with another -DSSDRAG_DEFAULT_MODEL_FILE) and
  # the one for dense cells (data/models/dense.toml), each reported on these runs with the campaign's own
  # exclusions and sem floor, as its fit.
  for built_in in default dense; do
    file=$out/built_in_model.toml report=$out/default_model  # as before there were two
    [ "$built_in" = default ] || file=$out/built_in_$built_in.toml report=$out/${built_in}_model
    "$build/closure/ssdrag-closure" model --built-in "$built_in" > "$file" ||
      { echo "main job: $build/closure/ssdrag-closure model --built-in $built_in failed: the build's $built_in model cannot be reported" >&2; exit 1; }
    echo "== the closure's built-in $built_in model ($file) on these runs -> $report/summary.md"
    "$build/calibrate/ssdrag-calibrate" report "$file" "${runs[@]}" --out "$report" "${selection[@]}" > "$report.log" 2>&1 ||
      { echo "main job: the $built_in model's report failed, see $report.log" >&2; exit 1; }
    awk -F'|' -v summary="$report/summary.md" -v model="$built_in" \
      '$2 ~ /^ *1 *$/ {gsub(/ /, "", $3); gsub(/ /, "", $6); printf "   %s (%s): chi2/n = %s on these runs (%s)\n", model, $3, $6, summary; exit}' \
      "$report.log"
    grep -m1 '^the model covers' "$report.log" | sed 's/^the model/   it/' || true
    # ... and whether it was fitted to these runs' materials (the lines that say otherwise, if any)
    sed -n '/^the model was fitted to other materials/,/^report written/{/^report written/d;s/^/   /;p}' "$report.log"
  done
fi

echo "== the closure with the fitted model ($out/model.toml), for the paper's glass mixtures (ssdrag-closure table)"
"$build/closure/ssdrag-closure" table --model "$out/model.toml"

if /usr/bin/python3 -c "import h5py, matplotlib" 2>/dev/null; then
  /usr/bin/python3 tools/plot_run.py "${runs[@]}" -o "$out/figures" > /dev/null
  echo "== figures: $out/figures (per run: Figs. 3, 4, 5, 6, 9 of the paper), report: $out/report/summary.md"
fi

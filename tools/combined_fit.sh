#!/usr/bin/env bash
# One fit of the runs of several campaigns together (e.g. the reference campaign and the dense one):
#   bash tools/combined_fit.sh BUILD_DIR CAMPAIGN CAMPAIGN...
#   bash tools/combined_fit.sh build data/campaigns/reference data/campaigns/dense   # data/models/dense.toml
# Each campaign is run by tools/main_job.sh first, as if called from here (its runs resume or are up to date,
# its own fit and report are written as always, to the same OUT_DIR), then the run files of each main job's
# fit (its OUT_DIR/runs.txt) are fitted at once with the first campaign's fit spec (its fit.toml, else the
# reference campaign's, which the main job's defaults are) into out/<name>+<name>.../ (model.toml, report/,
# models/: in the repository for its own campaigns, else where the command is given), its provenance naming
# the campaign "<name>+<name>...". When data/models/ ships a model of that combination (dense.toml:
# reference+dense) the fit is compared with it; `tools/default_model.py install OUT --model NAME` ships a new one.
set -euo pipefail
caller=$PWD
cd "$(dirname "$0")/.."
usage() { echo "usage: bash tools/combined_fit.sh BUILD_DIR CAMPAIGN CAMPAIGN... (at least two campaigns)" >&2; exit 2; }
(($# >= 3)) || usage
from_caller() {  # as tools/main_job.sh: as given if absolute or if it exists from the caller's directory
  case "$1" in
    /*) echo "$1" ;;
    *) if [ -e "$caller/$1" ] && [ "$caller" != "$PWD" ]; then echo "$caller/$1"; else echo "$1"; fi ;;
  esac
}
build=$(realpath "$(from_caller "$1")")
shift
campaigns=() names=()
for c in "$@"; do
  c=$(from_caller "${c%/}")
  [ -d "$c" ] || { echo "combined fit: $c: no such campaign directory" >&2; exit 2; }
  campaigns+=("$(realpath "$c")")
  names+=("$(basename "$c")")
done
name=$(IFS=+; echo "${names[*]}")

repo=$(pwd -P)
said=$(mktemp)  # what a main job printed (not `tee /dev/stderr`: opening it truncates a log file on fd 2)
trap 'rm -f "$said"' EXIT
runs=()
for c in "${campaigns[@]}"; do
  echo "== main job: $c"
  # from the caller's directory, so that its OUT_DIR is the one a main job of the campaign alone would use
  if ! (cd "$caller" && bash "$repo/tools/main_job.sh" "$build" "$c") | tee "$said"; then
    echo "combined fit: the main job of $c failed (its message above); nothing was fitted together" >&2
    exit 1
  fi
  out=$(sed -n 's/^== calibration: [0-9]* run files -> \(.*\)\/model.toml$/\1/p' "$said")
  [ -n "$out" ] && [ -f "$out/runs.txt" ] ||
    { echo "combined fit: the main job of $c did not say which runs it fitted ($out/runs.txt)" >&2; exit 1; }
  mapfile -t produced < "$out/runs.txt"
  runs+=("${produced[@]}")
done

spec=(--spec "${campaigns[0]}/fit.toml")
[ -f "${campaigns[0]}/fit.toml" ] || spec=(--spec data/campaigns/reference/fit.toml)  # the main job's defaults
case "${campaigns[0]}/" in
  "$repo"/*) out=out/$name ;;
  *) out=$caller/out/$name ;;
esac
mkdir -p "$out"
echo "== combined calibration: ${#runs[@]} run files of ${names[*]} -> $out/model.toml"
"$build/calibrate/ssdrag-calibrate" fit "${runs[@]}" -o "$out/model.toml" --report "$out/report" \
  --models-dir "$out/models" "${spec[@]}" --campaign "$name"

shipped=""
for m in data/models/*.toml; do
  grep -qxF -e "campaign = '$name'" -e "campaign = \"$name\"" "$m" && shipped=$(basename "$m" .toml)
done
if [ -n "$shipped" ]; then
  echo "== the fit against data/models/$shipped.toml"
  python3 tools/default_model.py compare "$out" --model "$shipped" | sed 's/^/   /' ||
    echo "   (to ship this fit: python3 tools/default_model.py install $out --model $shipped)"
else
  echo "== no model in data/models/ is of $name (to ship this fit: python3 tools/default_model.py install $out --model NAME)"
fi

#!/usr/bin/env bash
# The ghosting table and pictures of docs/focus.md ("Ghosts"): drlf ghosting on every real set,
# the exact refocus at the set's default view with a disc 8 camera spacings wide and the default
# focus. Extra flags go to every run, so the same script gives the "after" column:
#
#   bash scripts/ghosting_figures.sh ../shared/data OUT_DIR                         # before
#   bash scripts/ghosting_figures.sh ../shared/data OUT_DIR --virtual-cameras auto  # after
#
# Writes OUT_DIR/<set>.json (drlf ghosting --json), OUT_DIR/<set>.png (the render beside its ghost
# map), OUT_DIR/<set>_small.png (the same, 640 pixels wide, as in docs/images/ghosting/) and
# OUT_DIR/table.md (one row per run). DRLF names the binary (default build/apps/drlf/drlf).
set -euo pipefail

if (($# < 2)); then
  sed -n '2,11p' "${BASH_SOURCE[0]}" | sed 's/^# \{0,1\}//'
  exit 2
fi
data=$1
out=$2
shift 2
drlf=${DRLF:-build/apps/drlf/drlf}
[[ -d $data ]] || { echo "ghosting_figures.sh: $data: no such folder" >&2; exit 1; }
mkdir -p "$out"

# name, folder, flags the set needs (AOS states no field of view: its notebooks use 50 degrees).
runs=(
  "aos-conifer-10|aos-conifer-10|--data-fov 50"
  "hci-backgammon|hci-backgammon|"
  "hci-backgammon-gt|hci-backgammon|--disparity-map $data/hci-backgammon/gt_disp_lowres.pfm"
  "lytro-illum-2067-9x9|lytro-illum-2067-9x9|"
  "stanford-lego-knights-17x17|stanford-lego-knights-17x17|"
  "toys-16x16|toys-16x16|--grid 16x16"
)
echo "| set | G | pixels measured | scene disparities |" >"$out/table.md"
echo "|---|---|---|---|" >>"$out/table.md"
for run in "${runs[@]}"; do
  IFS='|' read -r name folder flags <<<"$run"
  [[ -d $data/$folder ]] || { echo "skipping $name: $data/$folder is absent" >&2; continue; }
  # shellcheck disable=SC2086  # the flags are words
  "$drlf" -q --force ghosting "$data/$folder" --aperture disc --aperture-size 8 --json \
    --map "$out/$name.png" $flags "$@" >"$out/$name.json"
  oiiotool "$out/$name.png" --resize 640x0 -o "$out/${name}_small.png"
  python3 - "$out/$name.json" "$name" "$data/" >>"$out/table.md" <<'PY'
import json, sys
j = json.load(open(sys.argv[1]))
scene = j["scene"].replace(sys.argv[3], "")
print(f"| {sys.argv[2]} | {j['energy']:.3f} | {100 * j['fraction']:.0f}% | {scene} |")
PY
done
cat "$out/table.md"

#!/usr/bin/env bash
# The drlf demo: installs what is missing, builds the command line (Release), writes the built-in
# sample light field and renders the effects of the thesis with it (Isaksen 2000, Ch. 4):
# near and far focus, a tilted focal plane, a wide aperture that sees through the occluder,
# vignetting raw vs renormalised, a focal sweep with its GIF and MP4, and one render from Python
# (the module drlf, built beside the command line; docs/python.md).
#
#   bash scripts/demo.sh [--force] [OUTDIR]       (default OUTDIR: demo-output)
#
# An existing OUTDIR is refused, unless --force and it is a folder this script made before.
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."

out=demo-output
force=0
for a in "$@"; do
  case $a in
    --force) force=1 ;;
    -h | --help)
      sed -n '2,9p' "${BASH_SOURCE[0]}" | sed 's/^# \{0,1\}//'
      exit 0
      ;;
    -*) echo "demo.sh: unknown option $a (see --help)" >&2; exit 2 ;;
    *) out=$a ;;
  esac
done

marker=.drlf-demo
if [[ -e $out ]]; then
  if ((force)) && [[ -f $out/$marker ]]; then
    rm -rf -- "$out"
  elif ((force)); then
    echo "demo.sh: $out exists and was not made by demo.sh; not touching it" >&2
    exit 1
  else
    echo "demo.sh: $out already exists; pass --force to replace it, or name another folder" >&2
    exit 1
  fi
fi

echo "== setup and build (Release)"
bash scripts/setup.sh
bash scripts/build.sh drlf drlf_python
drlf=build/apps/drlf/drlf
# The interpreter the module was built for (CMake's Python3_EXECUTABLE).
python=$(sed -n 's/^_Python3_EXECUTABLE:INTERNAL=//p' build/CMakeCache.txt)

mkdir -p "$out"
touch "$out/$marker"
sample=$out/sample
step() { echo "== $*"; }

step "the built-in sample: 16x16 views of 320x240, ray cast (takes a few seconds)"
"$drlf" synth -o "$sample"
"$drlf" info "$sample" >"$out/info.txt"
cat "$out/info.txt"

# The tilted panel's plane, from the scene description: "point normal" as x,y,z strings.
read -r tilt_point tilt_normal < <("$drlf" synth --list-objects | awk -F'\t' '$3 == "tilted panel" { print $4, $5 }')

step "the classic light field: bilinear interpolation (tent of width 2), default focus"
"$drlf" render "$sample" -o "$out/default.png"

step "near focus: the occluder at depth 15, disc aperture 6 camera spacings wide"
"$drlf" render "$sample" -o "$out/focus_near.png" --focus-depth 15 --aperture disc --aperture-size 6

step "far focus: the back wall at depth 110"
"$drlf" render "$sample" -o "$out/focus_far.png" --focus-depth 110 --aperture disc --aperture-size 6

step "a tilted focal plane through the tilted panel ($tilt_point, normal $tilt_normal)"
"$drlf" render "$sample" -o "$out/focus_tilted.png" --focus-plane "$tilt_point" "$tilt_normal" \
  --aperture disc --aperture-size 8

step "seeing through the occluder: focus on the middle panel (depth 40), disc aperture 12 wide"
"$drlf" render "$sample" -o "$out/see_through.png" --focus-depth 40 --aperture disc --aperture-size 12

step "vignetting: a wide aperture near a corner of the camera surface, raw vs renormalised"
corner=(--position 5,4,-15 --aperture gaussian --aperture-size 10 --focus-depth 40)
"$drlf" render "$sample" -o "$out/vignetting_raw.png" "${corner[@]}" --vignetting raw \
  --weights "$out/vignetting_weights.png"
"$drlf" render "$sample" -o "$out/vignetting_renormalized.png" "${corner[@]}" --vignetting renormalize

step "a focal sweep from depth 14 to 110 (uniform in disparity), disc aperture 8"
"$drlf" sweep "$sample" -o "$out/sweep" --depths 14:110:24 --aperture disc --aperture-size 8

step "the same near focus from Python: one line, the same picture"
PYTHONPATH=build/python "${python:-python3}" -c "import drlf, numpy as np; lf = drlf.open('$sample'); drlf.write_image('$out/python_focus_near.png', lf.render(focus_depth=15, aperture='disc', aperture_size=6)); print('python_focus_near.png is focus_near.png:', np.array_equal(*(drlf.read_image(f'$out/{n}.png', linear=False) for n in ('python_focus_near', 'focus_near'))))"

echo
echo "Done. Everything is in $out/:"
echo "  sample/                       the light field (lightfield.json, views/, depth/, scene.json)"
echo "  info.txt                      drlf info of it"
echo "  default.png                   bilinear light field rendering"
echo "  focus_near.png focus_far.png  near and far focus"
echo "  focus_tilted.png              focal plane through the tilted panel"
echo "  see_through.png               a wide aperture sees past the occluder"
echo "  vignetting_raw.png            raw weights darken where the aperture leaves the cameras"
echo "  vignetting_renormalized.png   renormalised weights (vignetting_weights.png: the coverage)"
echo "  sweep/                        focal stack frames, sweep.json, sweep.gif, sweep.mp4"
echo "  python_focus_near.png         focus_near.png again, rendered from Python"

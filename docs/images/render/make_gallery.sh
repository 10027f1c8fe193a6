#!/usr/bin/env bash
# Regenerates the pictures of docs/render.md from a release build:
#   docs/images/render/make_gallery.sh [build/release/bin/posebench]
set -euo pipefail
cd "$(dirname "$0")"
posebench=${1:-../../../build/release/bin/posebench}
human=/usr/share/assimp/models/Collada/human.zae
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
view="--mesh $human --width 320 --height 240 --yaw 30"
for backend in embree osmesa egl; do
  "$posebench" --quiet render $view --backend "$backend" --out "$tmp/$backend"
  cp "$tmp/$backend/rgb.png" "backend_${backend}_rgb.png"
  cp "$tmp/$backend/depth_preview.png" "backend_${backend}_depth.png"
done
# The noise models at one view, 1.6 m from the body: ideal, kinect_v1, tof, stereo.
printf 'baseline_m: 0.12\nnum_disparities: 64\n' >"$tmp/stereo.yaml"
close="--mesh $human --width 320 --height 240 --yaw 30 --distance 1.6 --seed 1"
for sensor in ideal kinect_v1 tof; do
  "$posebench" --quiet render $close --sensor "$sensor" --out "$tmp/$sensor"
  cp "$tmp/$sensor/depth_preview.png" "sensor_${sensor}.png"
done
"$posebench" --quiet render $close --sensor stereo --sensor-config "$tmp/stereo.yaml" \
  --out "$tmp/stereo"
cp "$tmp/stereo/depth_preview.png" sensor_stereo.png
cp "$tmp/stereo/left.png" stereo_left.png

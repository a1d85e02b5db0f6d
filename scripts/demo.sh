#!/usr/bin/env bash
# The main job on the embedded default data: installs the dependencies, builds, and writes to
# out/demo/ a third-trimester MRI phantom (32 WA) and a first-trimester ultrasound phantom (12 WA)
# with their label maps, images, landmarks and exact surfaces, plus pictures of both; then the
# first-trimester model: the 12 WA unit reconstructed from its label map (MLS; its meshes checked
# by gravida check: out/demo/us-12wa/meshes-checks/checks.json) and placed into the
# built-in woman body by the three landmarks (out/demo/embed-12wa/, picture embed-12wa.png), and
# the standing posture of that model (out/demo/standing-12wa/, picture standing-12wa.png), a fat
# layer sculpted on it and settled under standing gravity (examples/fat/belly.strokes.json, the
# default no-fat lines: out/demo/fat-12wa/, picture fat-12wa.png), and
# that model as a 2 mm voxel model with tissue properties at 64 MHz for FDTD codes (NIfTI,
# MetaImage, gprMax: out/demo/voxels-12wa/, picture voxels-12wa-sagittal.png); and the seeds'
# 13-week model from its scene file (examples/models/13wa-us.json), standing with fat, by
# `gravida build`, with its validation report (out/demo/model-13wa/report.html); and the seeds'
# 32-week model the same way (out/demo/model-32wa/): a third-trimester pregnant woman.
set -euo pipefail
root=$(cd "$(dirname "$0")/.." && pwd)
"$root/scripts/install-deps.sh"
"$root/scripts/build.sh"
g="$root/build/bin/gravida"
out=${1:-$root/out/demo}
mkdir -p "$out"
"$g" phantom --ga 32 --modality mri -o "$out/mri-32wa"
"$g" phantom --ga 12 --modality us -o "$out/us-12wa"
for p in mri-32wa us-12wa; do
  for plane in axial sagittal coronal; do
    "$g" snapshot --image "$out/$p/image.nii.gz" --labels "$out/$p/labels.nii.gz" --opacity 0.35 \
      --plane "$plane" -o "$out/$p-$plane.png"
  done
done
xvfb-run -a -s "-screen 0 1280x1024x24" "$g" render --views anterior left oblique --size 500 \
  "$out"/mri-32wa/truth/{fetal_body,placenta,umbilical_cord,maternal_bone}.vtp -o "$out/mri-32wa-3d.png"
xvfb-run -a -s "-screen 0 1280x1024x24" "$g" render --views anterior left oblique --size 500 \
  "$out"/us-12wa/truth/{fetal_body,placenta}.vtp -o "$out/us-12wa-3d.png"
"$g" reconstruct "$out/us-12wa/labels.nii.gz" -o "$out/us-12wa/meshes"
xvfb-run -a -s "-screen 0 1280x1024x24" "$g" check "$out/us-12wa/meshes" -o "$out/us-12wa/meshes-checks"
xvfb-run -a -s "-screen 0 1280x1024x24" "$g" embed --ufu "$out/us-12wa/meshes" -o "$out/embed-12wa"
cp "$out/embed-12wa/embed.png" "$out/embed-12wa.png"
xvfb-run -a -s "-screen 0 1280x1024x24" "$g" simulate "$out/embed-12wa" -o "$out/standing-12wa"
cp "$out/standing-12wa/simulate.png" "$out/standing-12wa.png"
xvfb-run -a -s "-screen 0 1280x1024x24" "$g" fat "$out/standing-12wa" \
  --strokes "$root/examples/fat/belly.strokes.json" --settle -o "$out/fat-12wa"
cp "$out/fat-12wa/fat.png" "$out/fat-12wa.png"
"$g" voxelize "$out/fat-12wa" -o "$out/voxels-12wa"
for plane in sagittal coronal; do cp "$out/voxels-12wa/$plane.png" "$out/voxels-12wa-$plane.png"; done
# The same kind of model from one scene file: the seeds' 13-week model standing with the fat
# layer, built stage by stage through the cache, with its validation report
# (out/demo/model-13wa/, report.html; docs/scene.md).
xvfb-run -a -s "-screen 0 1280x1024x24" "$g" build "$root/examples/models/13wa-us.json" \
  --set posture.name=standing --set fat.strokes=../fat/belly.strokes.json -o "$out/model-13wa"
# A third-trimester pregnant woman from one scene file: the seeds' 32-week model (the MRI phantom
# reconstructed, the built-in body deformed to host its uterus, stood up, the fat layer, the voxel
# model; out/demo/model-32wa/, report.html; pictures out/demo/model-32wa-*.png; about 3 minutes).
xvfb-run -a -s "-screen 0 1280x1024x24" "$g" build "$root/examples/models/32wa-mri-cephalic.json" \
  --set posture.name=standing --set fat.strokes=../fat/belly.strokes.json -o "$out/model-32wa"
for s in embed simulate fat; do cp "$out/model-32wa/$s/$s.png" "$out/model-32wa-$s.png"; done
cp "$out/model-32wa/voxelize/sagittal.png" "$out/model-32wa-voxels-sagittal.png"
"$g" info "$out/mri-32wa/labels.nii.gz"
echo "demo: wrote $out"

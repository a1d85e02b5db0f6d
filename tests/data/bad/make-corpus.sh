#!/usr/bin/env bash
# Regenerates the bad-input corpus (see README.md). Usage: make-corpus.sh [path/to/gravida]
set -euo pipefail
cd "$(dirname "$0")"
G=${1:-../../../build/bin/gravida}
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT

nrrd() { # file type sizes directions [dimension] [extra header lines]
  printf 'NRRD0004\ntype: %s\ndimension: %s\nspace: left-posterior-superior\nsizes: %s\nspace directions: %s\n%bspace origin: (0,0,0)\nencoding: raw\nendian: little\n\n' \
    "$2" "${5:-3}" "$3" "$4" "${6:-}" > "$1"
}
f32() { printf "$1"; } # little-endian float bytes

: > empty.nii
printf 'this is not an image\n' > not_an_image.nii.gz
nrrd "$tmp/big.nrrd" uint8 "32 32 32" "(1,0,0) (0,1,0) (0,0,1)"
head -c 32768 /dev/urandom >> "$tmp/big.nrrd"
"$G" convert "$tmp/big.nrrd" "$tmp/big.nii.gz"
head -c $(( $(stat -c %s "$tmp/big.nii.gz") / 2 )) "$tmp/big.nii.gz" > truncated.nii.gz
nrrd "$tmp/small.nrrd" uint8 "16 16 16" "(1,0,0) (0,1,0) (0,0,1)"
head -c 4096 /dev/urandom >> "$tmp/small.nrrd"
"$G" convert "$tmp/small.nrrd" "$tmp/small.nii"
"$G" convert "$tmp/small.nrrd" "$tmp/small.mha"
head -c $(( $(stat -c %s "$tmp/small.nii") / 2 )) "$tmp/small.nii" > truncated.nii
head -c $(( $(stat -c %s "$tmp/small.mha") / 2 )) "$tmp/small.mha" > truncated.mha
printf 'ObjectType = Image\nNDims = 3\nDimSize = 8 8 8\nElementSpacing = 1 1 1\nElementType = MET_UCHAR\nElementDataFile = LOCAL\n' > truncated_raw.mha
head -c 100 /dev/zero >> truncated_raw.mha
printf 'ObjectType = Image\nNDims = 3\nDimSize = 8 8 8\nElementSpacing = 1 1 1\nElementType = MET_UCHAR\nElementDataFile = missing_data.raw\n' > missing_data.mhd
nrrd truncated.nrrd uint8 "8 8 8" "(1,0,0) (0,1,0) (0,0,1)"; head -c 100 /dev/zero >> truncated.nrrd
nrrd rgb.nrrd uint8 "3 4 4 4" "none (1,0,0) (0,1,0) (0,0,1)" 4 "kinds: RGB-color domain domain domain\n"
head -c 192 /dev/zero >> rgb.nrrd
nrrd four_d.nrrd uint8 "4 4 4 3" "(1,0,0) (0,1,0) (0,0,1) none" 4 "kinds: domain domain domain list\n"
head -c 192 /dev/zero >> four_d.nrrd
printf 'NRRD0004\ntype: uint8\ndimension: 2\nsizes: 4 4\nspacings: 1 1\nencoding: raw\n\n' > two_d.nrrd
head -c 16 /dev/zero >> two_d.nrrd
nrrd sheared.nrrd uint8 "4 4 4" "(1,0,0) (0.5,1,0) (0,0,1)"; head -c 64 /dev/zero >> sheared.nrrd
nrrd fractional_labels.nrrd float "2 2 2" "(1,0,0) (0,1,0) (0,0,1)"
for i in 1 2 3 4 5 6 7 8; do f32 '\x00\x00\x00\x3f'; done >> fractional_labels.nrrd
nrrd nan.nrrd float "2 2 2" "(1,0,0) (0,1,0) (0,0,1)"
for i in 1 2 3 4 5 6 7; do f32 '\x00\x00\x80\x3f'; done >> nan.nrrd; f32 '\x00\x00\xc0\x7f' >> nan.nrrd
printf 'ObjectType = Image\nNDims = 3\nDimSize = 2 2 2\nElementSpacing = 1 0 1\nElementType = MET_UCHAR\nElementDataFile = LOCAL\n' > negative_spacing.mha
head -c 8 /dev/zero >> negative_spacing.mha

# Meshes
{ head -c 80 /dev/zero; printf '\x0c\x00\x00\x00'; head -c 100 /dev/zero; } > truncated.stl
printf 'v 0 0 0\nv 1 0 0\nv 0 nan 0\nf 1 2 3\n' > nan_point.obj
printf 'ply\nformat ascii 1.0\nelement vertex 3\nproperty float x\nproperty float y\nproperty float z\nelement face 0\nproperty list uchar int vertex_indices\nend_header\n0 0 0\n1 0 0\n0 1 0\n' > no_faces.ply
printf '<?xml version="1.0"?>\n<VTKFile type="PolyData"><PolyData><Piece NumberOfPoints="3"' > garbage.vtp

# Landmarks
mrk() { printf '{"@schema": "https://raw.githubusercontent.com/slicer/slicer/master/Modules/Loadable/Markups/Resources/Schema/markups-schema-v1.0.3.json#",\n "markups": [{"type": "Fiducial", "coordinateSystem": "%s", "controlPoints": [%s]}]}\n' "$1" "$2"; }
mrk LPS '{"label": "RightFemoralHead", "position": [-86, 0, 0]}, {"position": [86, 0, 0]}' > no_label.mrk.json
mrk LPS '{"label": "A", "position": [1, 2, 3]}, {"label": "A", "position": [4, 5, 6]}' > duplicate_label.mrk.json
mrk LPS '{"label": "A", "position": [1, 2, 3]}, {"label": "B", "position": [0, 0, 0], "positionStatus": "missing"}' > undefined_point.mrk.json
printf '{"markups": [{"type": "Fiducial", "controlPoints": [{"label": "A", "position": [1, 2, ]}]}]}\n' > bad_syntax.mrk.json
mrk XYZ '{"label": "A", "position": [1, 2, 3]}' > unknown_system.mrk.json
printf '# Markups fiducial file version = 4.11\n# CoordinateSystem = LPS\n# columns = id,x,y,z,ow,ox,oy,oz,vis,sel,lock,label,desc,associatedNodeID\nvtkMRMLMarkupsFiducialNode_1,1,nan,3,0,0,0,1,1,1,0,A,,\n' > nonfinite.fcsv

# Label tables
printf '# ITK-SnAP Label Description File\n    0     0    0    0        0  0  0    "Clear Label"\n    1   300    0    0        1  1  1    "too red"\n' > bad_colour.txt
printf '    0     0    0    0        0  0  0    "Clear Label"\n    1   255    0    0        1  1  1    "no end\n' > unclosed_quote.txt
printf '# Color table file\n# 2 values\n4 amniotic_fluid 68 172 230 255\n4 fluid_again 68 172 230 255\n' > duplicate_value.ctbl
echo "corpus written to $(pwd)"

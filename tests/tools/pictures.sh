#!/usr/bin/env bash
# Renders the pictures, explain texts, EXR layers and stroke exports a refactor must keep
# byte-identical, with the painterly binary BIN, into OUT; compare two runs with
# `diff -r OUT_A OUT_B` (or `cmp` per file). Needs ../shared/models for the model cases.
# Usage: tests/tools/pictures.sh BIN OUT
set -euo pipefail
bin=$(realpath "$1")
out=$2
mkdir -p "$out"
cd "$(dirname "$0")/../.."
models=../shared/models
size=(--width 480 --height 270)
n=0
case_() { # NAME ARGS...: a render and its --explain text
    local name=$1
    shift
    "$bin" render "$@" --explain > "$out/$name.explain.txt"
    "$bin" render "$@" --out "$out/$name.png" > /dev/null 2> "$out/$name.log" ||
        { cat "$out/$name.log" >&2; exit 1; }
    n=$((n + 1))
}
case_ default "${size[@]}"
for scene in scenes/*.toml; do
    case_ "scene-$(basename "$scene" .toml)" --scene "$scene" "${size[@]}"
done
case_ anchor-screen --anchor screen "${size[@]}"
case_ anchor-surface --anchor surface "${size[@]}"
case_ vertex --pipeline vertex "${size[@]}"
case_ layers --layers 3 "${size[@]}"
case_ curves --stroke curve "${size[@]}"
case_ impasto --on impasto --on canvas "${size[@]}"
case_ shadows --on shadows "${size[@]}"
case_ bleed0 --bleed 0 "${size[@]}"
case_ gl-flat --off tangent_align --off depth_scale "${size[@]}"
if [ -d "$models" ]; then
    case_ spot --model "$models/spot.obj" --yaw 150 "${size[@]}"
    case_ bunny --model "$models/stanford-bunny.obj" --anchor screen "${size[@]}"
    for f in "$models"/gltf/*.gltf; do
        case_ "gltf-$(basename "$f" .gltf)" --model "$f" "${size[@]}"
    done
    case_ rigged-t --model "$models/gltf/RiggedFigure.gltf" --on shadows "${size[@]}"
fi
# The EXR layers (every one) and the stroke exports.
"$bin" render "${size[@]}" --out "$out/aov.png" --aov "$out/aov.exr" > /dev/null 2>&1
"$bin" render "${size[@]}" --scene scenes/still-life.toml --out "$out/export.png" \
    --strokes "$out/export.json" > /dev/null 2>&1
"$bin" render "${size[@]}" --stroke curve --out "$out/export-curve.png" \
    --strokes "$out/export-curve.svg" > /dev/null 2>&1
# A short animation, turntable and (with the models) a skinned figure's.
"$bin" animate "${size[@]}" --frames 0..3 --out "$out/animate" > /dev/null 2>&1
if [ -d "$models" ]; then
    "$bin" animate "${size[@]}" --model "$models/gltf/RiggedSimple.gltf" --time 0..0.5 --fps 4 \
        --out "$out/animate-rig" > /dev/null 2>&1
fi
rm -f "$out"/*.log
echo "$n renders, with their explain texts, the EXR, the exports and two sequences in $out"

#!/bin/sh
# Times MuJoCo's own offscreen sample (record.cc, libmujoco-samples) beside
# render_benchmark on the same scene at the same size, and prints the three fps.
#   record_sample_benchmark.sh RENDER_FIXTURE RENDER_BENCHMARK WORK_DIR
# Rows: the video pipeline's frames (chase camera, overlays, HUD), the same plus H.264
# encoding, the bare renderer with the sample's own camera (like for like), record.cc.
# record.cc renders at the model's offwidth x offheight, so the fixture's scene.xml is
# copied with offwidth="1280" offheight="720", offsamples="0" and shadowsize="2048"
# (our renderer's pinned settings). Its raw RGB frames are counted through a pipe
# (not stored). It also steps the physics between frames; a run with fps so low that
# it renders one frame measures that cost, which is subtracted.
set -eu
fixture=$1
benchmark=$2
work=$3
samples=/usr/share/doc/libmujoco-samples/examples
duration=4
fps=30

mkdir -p "$work"
"$fixture" "$work/run" >/dev/null
sed -e 's|offwidth="[0-9]*"|offwidth="1280"|' -e 's|offheight="[0-9]*"|offheight="720"|' \
    -e 's|<quality |<quality offsamples="0" |' -e 's|shadowsize="[0-9]*"|shadowsize="2048"|' \
  "$work/run/scene.xml" >"$work/run/scene_1280x720.xml"
grep -q 'offwidth="1280" offheight="720"' "$work/run/scene_1280x720.xml"
grep -q '<quality offsamples="0" shadowsize="2048"' "$work/run/scene_1280x720.xml"

# Compiled now, with the flags the sample documents for OSMesa.
g++ -O2 -std=c++17 -DMJ_OSMESA -I"$samples" "$samples/record.cc" -o "$work/record" \
  $(pkg-config --cflags --libs osmesa) -lmujoco

# The sample writes frames to its rgbfile and progress dots to stdout, both here to
# /dev/stdout; the dots are fewer than one frame's bytes. It exits with status 1.
# /usr/bin/time gives wall, user and system seconds of each pass.
frame_bytes=$((1280 * 720 * 3))
record() {
  { /usr/bin/time -f "%e %U %S" -o "$work/time_$2" \
      "$work/record" "$work/run/scene_1280x720.xml" $duration $1 /dev/stdout || true; } | wc -c
}
bytes=$(record $fps all)
one_bytes=$(record 0.001 one)
frames=$((bytes / frame_bytes))
one=$((one_bytes / frame_bytes))

"$benchmark" --benchmark_format=console --benchmark_counters_tabular=true | tee "$work/render_benchmark.txt"

# Columns of a tabular line: name, real time, unit, CPU time, unit, iterations, fps, frames.
# Steady state: each side's one-frame pass (setup, and for record.cc loading and
# physics) is subtracted from its full pass.
awk -v frames="$frames" -v one="$one" -v all="$(tail -n 1 "$work/time_all")" \
    -v single="$(tail -n 1 "$work/time_one")" '
/^BM_Render1280x720/ { r_wall = $2; r_cpu = $4; r_n = $8; r_fps = $7 }
/^BM_RenderSetupAndOneFrame1280x720/ { s_wall = $2; s_cpu = $4 }
/^BM_RenderEncode1280x720/ { e_wall = $2; e_cpu = $4; e_n = $8; e_fps = $7 }
/^BM_RenderSampleCamera1280x720/ { c_wall = $2; c_cpu = $4; c_n = $8; c_fps = $7 }
END {
  split(all, a, " "); split(single, b, " ")
  wall = a[1] - b[1]; cpu = a[2] + a[3] - b[2] - b[3]; n = frames - one
  printf "\nrecord.cc: %d frames, %.2f s wall, %.2f s CPU; one-frame pass: %.2f s wall, %.2f s CPU\n", frames, a[1], a[2] + a[3], b[1], b[2] + b[3]
  printf "%-34s %10s %12s %14s\n", "1280x720, same scene", "fps", "steady fps", "CPU ms/frame"
  printf "%-34s %10s %12.2f %14.1f\n", "stonewalk render", r_fps, 1000 * (r_n - 1) / (r_wall - s_wall), (r_cpu - s_cpu) / (r_n - 1)
  printf "%-34s %10s %12.2f %14.1f\n", "stonewalk render + H.264 encode", e_fps, 1000 * (e_n - 1) / (e_wall - s_wall), (e_cpu - s_cpu) / (e_n - 1)
  printf "%-34s %10s %12.2f %14.1f\n", "stonewalk renderer, sample camera", c_fps, 1000 * (c_n - 1) / (c_wall - s_wall), (c_cpu - s_cpu) / (c_n - 1)
  printf "%-34s %10.2f %12.2f %14.1f\n", "record.cc (raw RGB)", frames / a[1], n / wall, 1000 * cpu / n
}' "$work/render_benchmark.txt"

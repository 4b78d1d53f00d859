#!/usr/bin/env bash
# Installs the Debian (bookworm) packages stonewalk builds and runs with.
# Only the missing ones are installed; a machine that has them all is left alone.
set -euo pipefail

packages=(
  cmake g++ make pkg-config
  libmujoco-dev libmujoco-samples     # MuJoCo 2.2.2 physics + its record.cc sample
  libqhull-dev                        # MuJoCo's CMake config names its headers
  libosmesa6-dev                      # off-screen OpenGL for headless rendering
  libeigen3-dev                       # linear algebra
  libopencv-dev                       # image I/O, SSIM (contrib quality), video decoding in tests
  libavcodec-dev libavformat-dev      # video.mp4: H.264 encoding (libx264) and MP4 muxing
  libswscale-dev libavutil-dev        # video.mp4: BGR to YUV 4:2:0, libav utilities
  libassimp-dev                       # mesh import/export (OBJ, STL, glTF)
  coinor-libipopt-dev                 # gait optimisation (NLP solver)
  libmgl-dev                          # MathGL plots (PNG/SVG)
  libtomlplusplus-dev                 # scenario files
  nlohmann-json3-dev                  # run.json, stones.json, gait files
  libtinyxml2-dev                     # composing scene.xml from the robot and the course
  libcli11-dev                        # command line
  libgtest-dev libbenchmark-dev       # tests and benchmarks
  libalglib-dev                       # QP oracle in tests
  ffmpeg                              # ffprobe in video tests
  chromium                            # headless screenshot of report.html
  parallel                            # GNU parallel: the README's sharded suite, and its test
  python3 python3-yaml                # the docs/ci workflow files' YAML test
  clang-format-14                     # the format check of the project's C++ files
)

missing=()
for p in "${packages[@]}"; do
  if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed"; then
    missing+=("$p")
  fi
done

if ((${#missing[@]} == 0)); then
  echo "install-deps: all ${#packages[@]} packages present"
  exit 0
fi

echo "install-deps: installing ${missing[*]}"
SUDO=""
if [[ $(id -u) -ne 0 ]]; then SUDO="sudo"; fi
export DEBIAN_FRONTEND=noninteractive
$SUDO apt-get update -qq
$SUDO apt-get install -y -qq --no-install-recommends "${missing[@]}"

#!/usr/bin/env bash
# evacsim set-up on Debian 12: installs the missing packages (only those),
# configures and builds, then either runs the default scene or the tests.
#   ./setup.sh run    build evacsim and run the campus (medium messiness) into out/ (with a video)
#   ./setup.sh test   build everything and pass the whole test suite
set -euo pipefail

mode="${1:-run}"
case "$mode" in run|test) ;; *) echo "usage: $0 run|test" >&2; exit 2 ;; esac
cd "$(dirname "${BASH_SOURCE[0]}")"

packages=(
  g++ make cmake pkg-config ccache
  libeigen3-dev coinor-libipopt-dev
  libblas-dev liblapack-dev  # ipopt.pc links -llapack -lblas; the -dev package does not pull them
  libyaml-cpp-dev libcli11-dev nlohmann-json3-dev
  libopencv-dev              # images, video (H.264 through its FFmpeg backend, in-process), play's window
  libassimp-dev libbullet-dev  # the 3D world: mesh files of any format, collisions and sight
  libosmesa6-dev             # off-screen OpenGL on the CPU (llvmpipe): the rendered views
  libgtest-dev libgmock-dev  # configure reads tests/ in both modes
  libboost-dev               # Boost.Geometry and Boost.Math (analyze), header-only
)
if [[ "$mode" == test ]]; then
  packages+=(ffmpeg)   # ffprobe: the CLI test counts the video's frames
  packages+=(python3)  # the asset generators, which a test reruns and compares
  packages+=(xvfb xauth xdotool)  # play's window: a virtual display (xvfb-run) and the keys sent to it
  # The Slurm test (ctest -L slurm) starts its own munged, slurmctld and slurmd from
  # these, on its own key, socket and ports; the packages' services are not used.
  packages+=(slurm-wlm munge)
fi
missing=()
for p in "${packages[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if ((${#missing[@]})); then
  echo "setup: installing ${missing[*]}" >&2
  sudo=()
  if [[ $(id -u) -ne 0 ]]; then
    command -v sudo >/dev/null || { echo "setup: need root or sudo to install ${missing[*]}" >&2; exit 1; }
    sudo=(sudo)
  fi
  "${sudo[@]}" apt-get update -qq
  DEBIAN_FRONTEND=noninteractive "${sudo[@]}" apt-get install -y -qq --no-install-recommends "${missing[@]}"
fi

jobs=$(nproc 2>/dev/null || echo 2)
# ccache hits across clones in other folders (CI builds a fresh clone).
export CCACHE_BASEDIR="$PWD" CCACHE_NOHASHDIR=1
cmake -S . -B build -DCMAKE_BUILD_TYPE=Release >/dev/null
if [[ "$mode" == run ]]; then
  cmake --build build --target evacsim -j "$jobs"
  ./build/evacsim run scenes/campus.yaml --messiness medium --out out --video out/run.mp4
else
  cmake --build build -j "$jobs"
  ctest --test-dir build --output-on-failure -j "$jobs"
fi

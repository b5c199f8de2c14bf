#!/usr/bin/env bash
# Installs every Debian 12 package EHSS Lab needs to build, run, test and package.
# Non-interactive and idempotent: packages already present are skipped by apt-get.
# Usage: packaging/install-deps.sh        (as root, or with sudo available)
set -euo pipefail

packages=(
  # toolchain
  build-essential cmake ninja-build pkg-config git file dpkg-dev
  # fuzz preset: clang with libFuzzer and the sanitizer runtimes
  clang libclang-rt-14-dev
  # Qt 6 (Widgets, Charts, SerialBus, Test, translations); Charts needs the OpenGL dev package;
  # qt6-translations-l10n has Qt's own qtbase_de.qm (German standard buttons with --lang de)
  qt6-base-dev qt6-charts-dev qt6-serialbus-dev libqt6opengl6-dev qt6-tools-dev
  qt6-tools-dev-tools qt6-l10n-tools libgl1-mesa-dev qt6-svg-dev qt6-translations-l10n
  # numerics and I/O
  libeigen3-dev libsundials-dev nlohmann-json3-dev libmodbus-dev libmatio-dev zlib1g-dev libnlopt-cxx-dev
  # tests: interop peers, screenshots, desktop-file and AppStream validation, fonts
  mbpoll python3-pymodbus desktop-file-utils appstream fonts-dejavu-core
  # packaging: man pages from --help
  help2man
  # python package and studies: the ehss module (pybind11, numpy), its pytest suite, pandas
  # frames, the notebook's plots and execution, Dask sweeps
  pybind11-dev python3-dev python3-numpy python3-pandas python3-matplotlib python3-pytest
  python3-nbconvert jupyter-nbconvert jupyter-core python3-ipykernel python3-distributed
  # Slurm single-node test: the daemons tests/cluster starts itself, the clients, munge auth
  slurmctld slurmd slurm-client munge
)

SUDO=""
if [ "$(id -u)" -ne 0 ]; then SUDO="sudo"; fi
export DEBIAN_FRONTEND=noninteractive

missing=()
for p in "${packages[@]}"; do
  [ "$(dpkg-query -W -f='${Status}' "$p" 2>/dev/null || true)" = "install ok installed" ] || missing+=("$p")
done
if [ ${#missing[@]} -eq 0 ]; then
  echo "install-deps: all ${#packages[@]} packages already installed"
  exit 0
fi
echo "install-deps: installing ${#missing[@]} packages: ${missing[*]}"
$SUDO apt-get update -q
$SUDO apt-get install -y -q --no-install-recommends "${missing[@]}"

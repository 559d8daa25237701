#!/usr/bin/env bash
# Install every Debian 12 package sandswim needs to build, test and run.
# Usage: sudo tools/install-deps.sh        (root on CI and on the dev machines)
# munge, slurmctld, slurmd and slurm-client are for the sweep's SLURM test
# (tests/python/test_sweep_slurm.py), which starts its own one-node cluster
# in a temporary folder; the packages' own services need /etc/slurm/slurm.conf
# and stay off without it.
set -euo pipefail

PACKAGES=(
  build-essential cmake git xz-utils patch ca-certificates
  lammps liblammps-dev python3-lammps
  openmpi-bin libopenmpi-dev
  libfftw3-dev
  python3 python3-dev python3-numpy python3-matplotlib python3-pytest python3-tqdm
  snakemake
  munge slurmctld slurmd slurm-client
  libgtest-dev googletest pybind11-dev
)

SUDO=""
if [ "$(id -u)" != "0" ]; then SUDO="sudo"; fi

export DEBIAN_FRONTEND=noninteractive
missing=()
for p in "${PACKAGES[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if [ ${#missing[@]} -gt 0 ]; then
  echo "sandswim: installing ${missing[*]}"
  $SUDO apt-get update -q
  $SUDO apt-get install -y -q --no-install-recommends "${missing[@]}"
else
  echo "sandswim: all Debian packages present"
fi

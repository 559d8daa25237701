#!/usr/bin/env bash
# Build a small LAMMPS with the PLUGIN package (plus GRANULAR), from Debian's
# source package of the installed LAMMPS version, to test the fourth loading
# path: "plugin load build/libsandswim.so".  Debian's own lmp lacks PLUGIN.
#
# Usage: tools/build-plugin-host.sh [CACHE_ROOT]
#   Prints the path of the built lmp on its last line.  Takes ~15-30 minutes
#   on two cores the first time; cached afterwards (keyed by version).
set -euo pipefail

here=$(cd "$(dirname "$0")" && pwd)
cache_root="${1:-${SANDSWIM_CACHE:-${XDG_CACHE_HOME:-$HOME/.cache}/sandswim}}"
"$here/lammps-headers.sh" "$cache_root" >/dev/null

installed=$(dpkg-query -W -f='${Version}' liblammps0)
srcver=$(printf '%s' "$installed" | sed -E 's/\+b[0-9]+$//')
dest="$cache_root/plugin-host-$srcver"
if [ -x "$dest/bin/lmp" ] && [ -f "$dest/.complete" ]; then
  echo "$dest/bin/lmp"
  exit 0
fi

orig=$(ls "$cache_root/dl-$srcver"/lammps_*.orig.tar.*)
rm -rf "$dest"
mkdir -p "$dest"
tar -xf "$orig" -C "$dest"
srcdir=$(ls -d "$dest"/lammps-*)
mv "$srcdir" "$dest/lammps"

# same size settings as Debian's liblammps (LAMMPS_SMALLBIG); shared liblammps
# so that the plugin's undefined symbols resolve against this LAMMPS
cmake -S "$dest/lammps/cmake" -B "$dest/build" -DCMAKE_BUILD_TYPE=Release \
  -DBUILD_SHARED_LIBS=ON -DBUILD_MPI=ON -DBUILD_OMP=OFF -DLAMMPS_SIZES=smallbig \
  -DPKG_PLUGIN=ON -DPKG_GRANULAR=ON -DWITH_JPEG=OFF -DWITH_PNG=OFF -DWITH_FFMPEG=OFF \
  -DWITH_GZIP=OFF -DLAMMPS_MACHINE=plugin -DCMAKE_INSTALL_PREFIX="$dest" \
  -DCMAKE_INSTALL_RPATH="$dest/lib" -DCMAKE_BUILD_WITH_INSTALL_RPATH=OFF >&2
cmake --build "$dest/build" -j"$(nproc)" >&2
mkdir -p "$dest/bin"
ln -sf "$dest/build/lmp_plugin" "$dest/bin/lmp"
rm -rf "$dest/lammps/examples" "$dest/lammps/doc" "$dest/lammps/potentials" "$dest/lammps/bench"
touch "$dest/.complete"
echo "$dest/bin/lmp"

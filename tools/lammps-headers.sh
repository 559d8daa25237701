#!/usr/bin/env bash
# Fetch the full LAMMPS headers (src/*.h, src/fmt/, and the GRANULAR and PLUGIN
# headers) that liblammps-dev does not ship, from Debian's source package of the
# exact installed LAMMPS version.
#
# Usage: tools/lammps-headers.sh [CACHE_ROOT]
#   Prints the path of the extracted LAMMPS "src" directory on its last line.
#   CACHE_ROOT defaults to ${XDG_CACHE_HOME:-$HOME/.cache}/sandswim.
#
# The result is cached outside the build tree, keyed by the source version, so
# a rebuild or a fresh build directory does not download again.
set -euo pipefail

cache_root="${1:-${SANDSWIM_CACHE:-${XDG_CACHE_HOME:-$HOME/.cache}/sandswim}}"

die() { echo "lammps-headers: $*" >&2; exit 1; }

installed=$(dpkg-query -W -f='${Version}' liblammps0 2>/dev/null) ||
  die "liblammps0 is not installed; run tools/install-deps.sh first"
# A binNMU (+bN) rebuilds the same source: the source version drops that suffix.
srcver=$(printf '%s' "$installed" | sed -E 's/\+b[0-9]+$//')

dest="$cache_root/lammps-$srcver"
if [ -f "$dest/.complete" ]; then
  echo "$dest/src"
  exit 0
fi

SUDO=""
if [ "$(id -u)" != "0" ]; then SUDO="sudo"; fi

# Enable deb-src for the same Debian archive and suites the binary came from.
if ! apt-get source --print-uris -q "lammps=$srcver" >/dev/null 2>&1; then
  list=/etc/apt/sources.list.d/sandswim-deb-src.sources
  echo "lammps-headers: enabling deb-src in $list" >&2
  tmp=$(mktemp)
  if ls /etc/apt/sources.list.d/*.sources >/dev/null 2>&1; then
    # deb822 style: copy the enabled "Types: deb" stanzas as deb-src stanzas
    awk 'BEGIN{RS=""; ORS="\n\n"} /(^|\n)Types:[ \t]*deb([ \t]|\n|$)/ && !/disabled/ {
           sub(/Types:[ \t]*deb/, "Types: deb-src"); print }' \
        /etc/apt/sources.list.d/*.sources > "$tmp"
  fi
  if [ -f /etc/apt/sources.list ]; then
    grep -E '^deb ' /etc/apt/sources.list | sed 's/^deb /deb-src /' > "$tmp.list" || true
    if [ -s "$tmp.list" ]; then $SUDO cp "$tmp.list" /etc/apt/sources.list.d/sandswim-deb-src.list; fi
  fi
  [ -s "$tmp" ] && $SUDO cp "$tmp" "$list"
  rm -f "$tmp" "$tmp.list"
  $SUDO apt-get update -q >&2
fi

# the downloaded source package stays in the cache (tools/build-plugin-host.sh
# builds a PLUGIN-enabled LAMMPS from it)
dl="$cache_root/dl-$srcver"
mkdir -p "$dl"
chmod 755 "$dl"  # apt drops privileges to _apt for the download
if ! ls "$dl"/lammps_*.dsc >/dev/null 2>&1; then
  ( cd "$dl" && apt-get source --download-only -q "lammps=$srcver" >&2 ) ||
    die "apt-get source lammps=$srcver failed (is deb-src enabled for this archive?)"
fi
work=$(mktemp -d)
trap 'rm -rf "$work"' EXIT

dsc=$(ls "$dl"/lammps_*.dsc)
dscver=$(sed -n 's/^Version: //p' "$dsc")
[ "$dscver" = "$srcver" ] ||
  die "source version $dscver does not match installed liblammps0 $installed (expected $srcver)"

orig=$(ls "$dl"/lammps_*.orig.tar.*)
mkdir -p "$work/x"
tar -xf "$orig" -C "$work/x" --no-wildcards-match-slash --wildcards \
  '*/src/*.h' '*/src/fmt/*' '*/src/GRANULAR/*.h' '*/src/PLUGIN/*.h' '*/src/main.cpp'
top=$(ls "$work/x")

# Debian's patches must not change what we extracted; say so loudly if they do.
debtar=$(ls "$dl"/lammps_*.debian.tar.*)
tar -xf "$debtar" -C "$work" debian/patches
if [ -f "$work/debian/patches/series" ]; then
  while read -r p; do
    [ -z "$p" ] && continue
    case "$p" in \#*) continue ;; esac
    if grep -E '^\+\+\+ ' "$work/debian/patches/$p" | grep -qE 'src/([^/]*\.h|fmt/|GRANULAR/.*\.h|PLUGIN/.*\.h)'; then
      ( cd "$work/x/$top" && patch -p1 -s -i "$work/debian/patches/$p" ) ||
        die "Debian patch $p touches the headers and does not apply"
    fi
  done < "$work/debian/patches/series"
fi

mkdir -p "$cache_root"
rm -rf "$dest"
mv "$work/x/$top" "$dest"
echo "$installed" > "$dest/.installed-version"
touch "$dest/.complete"
echo "$dest/src"

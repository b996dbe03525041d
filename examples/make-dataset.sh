#!/usr/bin/env bash
# Builds the bundled example dataset: real meshes from Debian's libcgal-demo
# (/usr/share/doc/libcgal-dev/data.tar.gz), listed one name per line in LIST.
# usage: examples/make-dataset.sh OUT_DIR [LIST]
set -euo pipefail
out=${1:?usage: make-dataset.sh OUT_DIR [LIST]}
list=${2:-$(dirname "$0")/datasets/default.txt}
tarball=${BONNET_CGAL_DATA:-/usr/share/doc/libcgal-dev/data.tar.gz}
[ -f "$tarball" ] || { echo "make-dataset: $tarball not found (apt-get install libcgal-demo)" >&2; exit 3; }
mkdir -p "$out"
members=()
while read -r name _; do
  case "$name" in ''|'#'*) continue ;; esac
  members+=("data/meshes/$name.off")
done <"$list"
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
tar -xzf "$tarball" -C "$tmp" "${members[@]}"
for m in "${members[@]}"; do
  # Copy only when the content differs, so the pipeline sees no change on a rerun.
  dst="$out/$(basename "$m")"
  cmp -s "$tmp/$m" "$dst" 2>/dev/null || cp "$tmp/$m" "$dst"
done
echo "make-dataset: ${#members[@]} meshes in $out"

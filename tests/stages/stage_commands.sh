# Sourced after lib.sh: CMD[stage] runs each stage once on small real inputs (the hand, 400
# vertices) in $T, in ORDER, each stage reading what the ones before it wrote. Needs T, MESHES
# and BIN.
# shellcheck disable=SC2034
declare -A CMD=(
  [remesh]="$MESHES/hand.off -o $T/r.ply --target-vertices 400"
  [conformal-map]="$T/r.ply -o $T/c.ply"
  [align]="$T/c.ply --surface $T/r.ply -o $T/a.ply"
  [rasterize-to-icosphere]="$T/r.ply $T/a.ply -o $T/x.h5"
  [cvt]="$T/x.h5 -o $T/v.ply"
  [dirac-reconstruct]="$T/v.ply -o $T/d.ply --steps 1"
  [place]="$T/v.ply $T/a.ply $T/r.ply -o $T/pl.ply"
  [area-calibrate]="$T/d.ply -o $T/f.ply"
  [evaluate]="$T/r.ply $T/f.ply -o $T/e.json --samples 2000"
  [render]="$T/f.ply -o $T/p.png --size 64x64"
  [stack]="$T/x.h5 $T/x.h5 $T/x.h5 --names a,b,c -o $T/s.h5"
  [interpolate]="$T/x.h5 $T/x.h5 -o $T/i --steps 2"
  [train-vae]="$T/s.h5 -o $T/m --epochs 1 --batch 2 --val-split 0"
  [sample]="$T/m -o $T/g --count 2"
  [evaluate-latent]="--stack $T/s.h5 -o $T/el.json"
)
ORDER="remesh conformal-map align rasterize-to-icosphere cvt dirac-reconstruct place area-calibrate
  evaluate render stack interpolate train-vae sample evaluate-latent"

# stage_built STAGE: true when $BIN has the stage. A missing one is a failure, except a learning
# stage of a build without LibTorch (BONNET_WITH_LEARN=OFF), which is skipped.
stage_built() {
  [ -x "$BIN/bonnet-$1" ] && return 0
  case "$1" in train-vae | sample) [ "${BONNET_WITH_LEARN:-ON}" = OFF ] && return 1 ;; esac
  bad "$1: $BIN/bonnet-$1 not built"
  return 1
}

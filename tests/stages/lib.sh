# Shared helpers of the stage end-to-end scripts (sourced). Sets T (a temporary directory
# removed on exit) and counts checks; finish with `report`.
T=$(mktemp -d)
trap '[ -n "${KEEP:-}" ] || rm -rf "$T"' EXIT
fails=0; passes=0
ok() { passes=$((passes + 1)); }
bad() { echo "FAIL: $*"; fails=$((fails + 1)); }

# expect_exit CODE FRAGMENT COMMAND...: the command (run with --quiet) exits CODE and prints
# one stderr line containing FRAGMENT.
expect_exit() {
  local code=$1 fragment=$2; shift 2
  "$@" --quiet 2>"$T/err" >/dev/null
  local rc=$?
  if [ "$rc" -ne "$code" ]; then bad "$*: exit $rc, expected $code ($(cat "$T/err"))"; return; fi
  [ "$(wc -l <"$T/err")" -le 1 ] || { bad "$*: more than one stderr line"; return; }
  grep -q -- "$fragment" "$T/err" || { bad "$*: message lacks '$fragment': $(cat "$T/err")"; return; }
  ok
}

# A script that checked nothing has not passed.
report() {
  echo "$passes passed, $fails failed"
  [ "$fails" -eq 0 ] && [ "$passes" -gt 0 ]
}

# Every manifest under $1 lists files whose hashes match.
manifests_agree() {
  python3 - "$1" <<'PY'
import glob, hashlib, json, os, sys
out = sys.argv[1]
found = glob.glob(out + "/**/*.manifest.json", recursive=True) if os.path.isdir(out) else \
    glob.glob(out + ".manifest.json")
for m in found:
    for o in json.load(open(m))["outputs"]:
        assert os.path.exists(o["path"]), (m, o["path"], "missing")
        assert hashlib.sha256(open(o["path"], "rb").read()).hexdigest() == o["sha256"], (m, o["path"])
PY
}

# True when the Slurm queue is empty; a squeue that fails (the controller busy) is not empty.
slurm_queue_empty() {
  local q
  q=$(squeue -h 2>/dev/null) && [ -z "$q" ]
}

# kill_stage STAGE ARGS_REGEX TRIES: SIGKILL the running bonnet-STAGE whose arguments start with
# ARGS_REGEX, as the OOM killer would, waiting up to TRIES × 50 ms for it. Only the stage
# binary itself matches (its argv[0] is the binary): make's shell around it carries the same
# text, and a kill that lands on that shell before it forks leaves an orphan that finishes the
# output. False if it was never seen.
kill_stage() {
  local pattern="^[^ ]*/bonnet-$1 $2"
  for _ in $(seq "$3"); do
    pkill -9 -f "$pattern" && return 0
    sleep 0.05
  done
  return 1
}

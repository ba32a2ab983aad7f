#!/usr/bin/env bash
# `a3d-bench submit --check` demonstrated on the example submission (issue 57's must-show): the example
# method of docs/examples/my-support-method installed into a scratch folder, a 2-episode submission of it
# checked (passes, its first episode re-run bit for bit), then a copy with an edited summary and a cell of
# another protocol (another base seed), each refused with its message. The protocol is shrunk to the
# cells' 2 episodes x 1 round with --episodes/--rounds, as tests/e2e/test_your_method.py does.
# Usage: bash scripts/demonstrate_submission_check.sh   (from the repository root; ~2 min on 2 cores)
set -uo pipefail
bench=(.venv/bin/python -m a3d_bench.cli)
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
cp -r docs/examples/my-support-method "$tmp/pkg"  # built there: pip leaves build/ beside its sources
rm -rf "$tmp/pkg/build" "$tmp"/pkg/*.egg-info
.venv/bin/python -m pip install -q --no-deps --no-build-isolation --no-index --target "$tmp/site" \
  "$tmp/pkg" > /dev/null 2>&1 || { echo "could not install the example method" >&2; exit 1; }
export PYTHONPATH="$tmp/site"
method=my_support_method:FarFaceSupport
small=(--episodes 2 --rounds 1 --rerun 1)
"${bench[@]}" benchmark --methods "$method" --tasks push --splits train --episodes 2 --rounds 1 --workers 1 \
  --out "$tmp/sub" --quiet > /dev/null 2>&1 || { echo "the example cells could not be made" >&2; exit 1; }
rm -f "$tmp/sub/benchmark.json"
printf '%s' '{"method": "'"$method"'", "source": {"package": "my-support-method", "version": "0.1.0"}, "code_commit": "example", "submitted_by": "the demonstration"}' > "$tmp/sub/submission.json"
show() {  # show LABEL DIR ARGS...: the check's exit code and its last lines
  local label=$1 dir=$2; shift 2
  "${bench[@]}" submit --check "$dir" "$@" > "$tmp/out" 2>&1; local rc=$?
  echo "## $label (exit $rc)"; echo '```'; sed "s|$tmp|TMP|g" "$tmp/out" | tail -6; echo '```'
}
show "the example submission" "$tmp/sub" "${small[@]}"
cp -r "$tmp/sub" "$tmp/edited"
cell=$(ls -d "$tmp"/edited/push-train-* | head -1)
.venv/bin/python - "$cell/summary.json" <<'PY'
import json, sys
p = sys.argv[1]; s = json.load(open(p)); s["success_mean"] = 0.99; json.dump(s, open(p, "w"))
PY
show "a copy with its summary edited to 0.99" "$tmp/edited" "${small[@]}"
"${bench[@]}" evaluate --method "$method" --task push --split train --episodes 2 --rounds 1 --seed 5 \
  --out "$tmp/other/push-train-mine" --quiet > /dev/null 2>&1
cp "$tmp/sub/submission.json" "$tmp/other/submission.json"
show "a cell of another protocol (base seed 5)" "$tmp/other" "${small[@]}"

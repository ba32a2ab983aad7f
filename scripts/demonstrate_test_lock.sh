#!/usr/bin/env bash
# The locked test tier demonstrated (issue 55's must-show; docs/results.md "The locked test tier, demonstrated"):
# every refusal run for real, printed as command, exit code and the message's last line, and the
# committed ledger's sha256 before and after (a refusal writes nothing). Nothing here makes a cell.
# Usage: scripts/demonstrate_test_lock.sh   (from the repository root; a few seconds per command)
set -uo pipefail
bench=.venv/bin/a3d-bench
py=.venv/bin/python
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
ledger=leaderboard/v1.0/test-ledger.jsonl
before=$(sha256sum "$ledger" | cut -c1-16)
show() {  # show LABEL CMD...: run it, print the exit code and the message's last line
  local label=$1; shift
  "$@" >"$tmp/out" 2>"$tmp/err"; local rc=$?
  local msg; msg=$(grep -v '^\s*$' "$tmp/err" | tail -1)
  local cmd="$*"
  printf "| %s | \`%s\` | %s | %s |\n" "$label" "${cmd//$tmp/TMP}" "$rc" "${msg//|/\\|}"
}
echo "| refusal | command | exit | message |"
echo "|---|---|---:|---|"
show "evaluate on test" $bench evaluate --method random --task screw --split test --episodes 1 --rounds 1 --out "$tmp/e"
show "benchmark without --final" $bench benchmark --methods random --tasks screw --splits test --episodes 1 --out "$tmp/b" --quiet
show "final run without who and why" $bench benchmark --final --methods random --tasks screw --episodes 1 --out "$tmp/f" --quiet
show "second final run without a reason" $bench benchmark --final --methods random --tasks screw,push,pull,pickup --episodes 100 --rounds 3 --out "$tmp/g" --quiet --requested-by demo --reason "a second look"
show "generate from test" $bench generate --task push --split test --samples 2 --out "$tmp/d"
show "select on test" $bench select --tasks push --candidate random --incumbent heuristic --split test --out "$tmp/s" --quiet
show "a probe on test" $py probes/probe_paired_supports.py --cells leaderboard/v1.0/cells --task push --split test --a random --b heuristic
show "the baseline script on test" env SPLITS=test METHODS=random EPISODES=1 scripts/measure_baselines.sh "$tmp/m" push
after=$(sha256sum "$ledger" | cut -c1-16)
echo
echo "ledger $ledger sha256 before ${before}..., after ${after}...; folders written under the demo's outputs: $(find "$tmp" -mindepth 1 -maxdepth 1 -type d | wc -l)"

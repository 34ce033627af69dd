#!/usr/bin/env bash
# scripts/deploy --dry-run on this build's binaries: the bundle is complete
# and self-contained (every library but the C library comes from its lib/),
# its programs start from it, its units start them on LoLA and V4L2, and it
# says what it would copy and run. Wrong use exits with 2 and a message.
set -uo pipefail
source_dir=$1 build_dir=$2
out=$(mktemp -d)
trap 'rm -rf "$out"' EXIT
failures=0
fail() { echo "FAIL: $*"; failures=$((failures + 1)); }

plan=$("$source_dir/scripts/deploy" nao-4.local --dry-run --build-dir "$build_dir" --out "$out" 2>&1)
[[ $? == 0 ]] || fail "dry run exited non-zero: $plan"
bundle="$out/slat"
for p in slat-lola-bridge slat-motion slat-perception slat-behavior slat-net; do
  [[ -x "$bundle/bin/$p" ]] || fail "bin/$p missing"
  unit="$bundle/systemd/$p.service"
  [[ -f "$unit" ]] || { fail "$p.service missing"; continue; }
  grep -q "ExecStart=/home/nao/slat/bin/$p .*--team 1 --player 4 " "$unit" || fail "$p.service: ExecStart"
  grep -q "LD_LIBRARY_PATH=/home/nao/slat/lib" "$unit" || fail "$p.service: LD_LIBRARY_PATH"
  # Every library outside the C library resolves inside the bundle.
  while read -r lib path; do
    case "$lib" in ld-linux*|libc.so*|libm.so*|libdl.so*|libpthread.so*|librt.so*|libresolv.so*|libutil.so*|linux-vdso*) continue ;; esac
    [[ "$path" == "$bundle/lib/"* ]] || fail "$p: $lib comes from $path, not the bundle"
  done < <(LD_LIBRARY_PATH="$bundle/lib" ldd "$bundle/bin/$p" | awk '/=>/{print $1, $3}')
  LD_LIBRARY_PATH="$bundle/lib" "$bundle/bin/$p" --help >/dev/null 2>&1 || fail "$p --help does not run from the bundle"
done
grep -q -- "--lola /tmp/robocup" "$bundle/systemd/slat-lola-bridge.service" || fail "the bridge does not talk to LoLA"
grep -q -- "--lola-bridge" "$bundle/systemd/slat-motion.service" || fail "motion does not run through the bridge"
grep -q -- "--source v4l2 --device /dev/video0" "$bundle/systemd/slat-perception.service" || fail "perception does not read V4L2"
grep -q "Wants=slat-lola-bridge.service slat-motion.service slat-perception.service slat-behavior.service slat-net.service" \
  "$bundle/systemd/slat.target" || fail "slat.target"
[[ -f "$bundle/config/field.yaml" && -f "$bundle/config/behavior.yaml" ]] || fail "config missing"
grep -q "nao@nao-4.local:/home/nao" <<<"$plan" || fail "the plan does not copy to the robot: $plan"
grep -q "systemctl --user enable slat.target" <<<"$plan" || fail "the plan does not enable the units"

err=$("$source_dir/scripts/deploy" --dry-run --build-dir "$build_dir" --out "$out" 2>&1); status=$?
[[ $status == 2 && "$err" == *"which robot"* ]] || fail "without a robot: status $status, '$err'"
err=$("$source_dir/scripts/deploy" nao --player 9 --dry-run --build-dir "$build_dir" --out "$out" 2>&1); status=$?
[[ $status == 2 && "$err" == *"--player 9"* ]] || fail "player 9: status $status, '$err'"
err=$("$source_dir/scripts/deploy" nao --dry-run --build-dir "$out/nothing" --out "$out" 2>&1); status=$?
[[ $status == 1 && "$err" == *"slat-lola-bridge is missing"* ]] || fail "no binaries: status $status, '$err'"

[[ $failures == 0 ]] && echo "deploy dry run: bundle complete" || exit 1

#!/usr/bin/env bash
# Builds and runs the sanitizer and fuzz checks (presets in CMakePresets.json):
#   asan  core + its tests under AddressSanitizer (leaks included) + UBSan    -> build-asan/
#   asan-gui  the worker stress test (see tsan) under ASan (leaks included) + UBSan, and the window
#         worker test (ui_test_sim_worker) under ASan + UBSan without the leak check   -> build-asan-gui/
#   tsan  the worker stress test (ui_test_worker_stress: the SimulationWorker driven from other
#         threads, no window) under ThreadSanitizer, suppressions in scripts/tsan.supp -> build-tsan/
#         ui_test_sim_worker is not run under TSan: its MainWindow (Qt, glib, Mesa llvmpipe, none of
#         them instrumented) gives ~27 reports all inside those libraries and, 10x slower, its
#         timed steps time out (5 min). The worker code it exercises is what the stress test drives.
#   fuzz  libFuzzer (clang) on parseScenarioJson, setScenarioNumber and the mission readers
#         (Plan, QGC WPL: import and export), bounded  -> build-fuzz/
# Usage: scripts/run-sanitizers.sh [asan] [asan-gui] [tsan] [fuzz]   (default: all four, in that order)
# Environment: MPC_FUZZ_SECONDS (per target, default 60), MPC_SANITIZER_JOBS (default nproc),
#   MPC_ASAN_EXCLUDE (ctest -E regex of core tests left out under ASan; default below).
# A fuzzer finding is left in build-fuzz/artifacts/<target>/ and fails the run: copy it to
# tests/core/fixtures/fuzz/ (parse-*, set-* or mission-*) so that test_fuzz_regressions replays it.
set -euo pipefail
cd "$(dirname "$0")/.."
parts=("$@")
[ ${#parts[@]} -eq 0 ] && parts=(asan asan-gui tsan fuzz)
for p in "${parts[@]}"; do
  case "$p" in asan|asan-gui|tsan|fuzz) ;; *) echo "run-sanitizers.sh: unknown part '$p' (asan, asan-gui, tsan, fuzz)" >&2; exit 2;; esac
done
jobs="${MPC_SANITIZER_JOBS:-$(nproc)}"
fuzz_seconds="${MPC_FUZZ_SECONDS:-60}"
want() { local p; for p in "${parts[@]}"; do [ "$p" = "$1" ] && return 0; done; return 1; }
want fuzz && fuzz_flag=--fuzz || fuzz_flag=
scripts/install-deps.sh $fuzz_flag
status=0
stamp() { echo "== $(date -u +%H:%M:%S) $*"; }

if want asan; then
  stamp "asan: build"
  cmake --preset asan >/dev/null
  cmake --build --preset asan --parallel "$jobs"
  stamp "asan: core tests"
  # The finite-difference solve compares against the analytic one, but the position MPC stops at
  # a wall-clock budget (0.25 s, core/control/position_mpc.cpp): 5-10x slower under ASan it is cut short
  # and differs by ~2e-2 > 1e-3. A timing effect, not a memory error, hence left out here. So is
  # the 200-run GNSS study (12 s here, over its 120 s under ASan, and its slowest solves would meet
  # that budget and fly otherwise), and the 400-run RTK studies (13 s here, minutes under ASan: 400
  # flights of the code one flight covers); the estimator they exercise is flown by the other flight tests.
  exclude=(-E "${MPC_ASAN_EXCLUDE-FiniteDifferenceOptionComputesTheSameSolutionTheSlowWay|GnssStudyOfTwoHundredRunsMeetsItsTargets|RtkStudyOfFourHundredRunsEndsWithinFiveCentimetres}")
  [ -z "${MPC_ASAN_EXCLUDE-x}" ] && exclude=()
  ctest --preset asan --parallel "$jobs" --timeout 900 "${exclude[@]}" || status=1
fi

if want asan-gui; then
  stamp "asan-gui: build the worker tests"
  cmake --preset asan-gui >/dev/null
  cmake --build --preset asan-gui --parallel "$jobs" --target test_worker_stress test_sim_worker
  stamp "asan-gui: worker stress test"
  ctest --preset asan-gui --timeout 600 || status=1
  # test_sim_worker drives the worker through the real window (Qt xcb, Mesa llvmpipe, OSG), under
  # ASan + UBSan but without the leak check: those uninstrumented libraries leave ~1 kB behind at
  # exit (libdbus, and a module already unloaded when LSan looks, which no suppression can name).
  # strict_string_checks is off too: libxkbcommon's strndup of an unterminated buffer is legal C
  # that the strict check reports. Leaks in our code stay covered by the stress test above.
  stamp "asan-gui: window worker test (no leak check)"
  ASAN_OPTIONS=detect_leaks=0:detect_stack_use_after_return=1 UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1 \
    ctest --test-dir build-asan-gui -R '^ui_test_sim_worker$' --output-on-failure --timeout 600 || status=1
fi

if want tsan; then
  stamp "tsan: build the worker stress test"
  cmake --preset tsan >/dev/null
  cmake --build --preset tsan --parallel "$jobs" --target test_worker_stress
  stamp "tsan: worker stress test"
  ctest --preset tsan --timeout 600 || status=1
fi

if want fuzz; then
  stamp "fuzz: build"
  cmake --preset fuzz >/dev/null
  cmake --build --preset fuzz --parallel "$jobs" --target fuzz_parse_scenario fuzz_set_number fuzz_parse_mission
  root=build-fuzz
  # Seed corpora: the shipped scenarios, the loader's fixtures and the kept findings.
  rm -rf "$root/seeds"
  mkdir -p "$root/seeds/parse" "$root/seeds/set" "$root/seeds/mission"
  cp tests/core/fixtures/missions/* "$root/seeds/mission/"
  cp tests/core/fixtures/fuzz/mission-* "$root/seeds/mission/" 2>/dev/null || true
  scenarios=(resources/scenarios/*.json tests/core/fixtures/*.json)
  cp "${scenarios[@]}" "$root/seeds/parse/"
  cp tests/core/fixtures/fuzz/parse-* "$root/seeds/parse/" 2>/dev/null || true
  cp tests/core/fixtures/fuzz/set-* "$root/seeds/set/" 2>/dev/null || true
  paths=("position_mpc.k1 2.5" "attitude_mpc.Q[2] 3" "obstacles[0].penalty.K 7" "obstacles[1].radius -1"
         "reference.waypoints[1][0] 9" "detection_range 2" "sample_time 0.05" "position_mpc.u_min[1] -3"
         "vehicle.mass 0" "duration 1e9")
  n=0
  for f in "${scenarios[@]}"; do
    for p in "${paths[@]}"; do
      n=$((n + 1))
      { echo "$p"; cat "$f"; } > "$root/seeds/set/seed-$n"
    done
  done
  for p in "${paths[@]}"; do n=$((n + 1)); echo "$p" > "$root/seeds/set/seed-$n"; done
  for t in parse set mission; do
    target=fuzz_${t}_scenario; dict=fuzz/scenario.dict
    [ $t = set ] && target=fuzz_set_number
    [ $t = mission ] && target=fuzz_parse_mission && dict=fuzz/mission.dict
    corpus="$root/corpus/$t"; artifacts="$root/artifacts/$target"
    mkdir -p "$corpus" "$artifacts"
    stamp "fuzz: $target for ${fuzz_seconds}s"
    if ! ASAN_OPTIONS=detect_leaks=1 UBSAN_OPTIONS=print_stacktrace=1:halt_on_error=1 \
        "$root/fuzz/$target" "$corpus" "$root/seeds/$t" -dict="$dict" \
        -max_total_time="$fuzz_seconds" -timeout=10 -rss_limit_mb=2048 -max_len=65536 \
        -print_final_stats=1 -artifact_prefix="$artifacts/" 2>"$root/$target.log"; then
      status=1
      echo "$target found a problem (log: $root/$target.log, inputs: $artifacts/):"
      grep -E "ERROR|SUMMARY|fuzz_(parse|set)|Test unit written" "$root/$target.log" | head -20
      # A CI machine is gone after the run: the log is the only place the input survives.
      for f in "$artifacts"/*; do
        [ -f "$f" ] && echo "input $(basename "$f"), base64 (decode into tests/core/fixtures/fuzz/): $(head -c 65536 "$f" | base64 -w0)"
      done
    fi
    grep -E "^stat::(number_of_executed_units|average_exec_per_sec|new_units_added|peak_rss_mb)|^#[0-9]+.*DONE" \
      "$root/$target.log" || true
  done
fi
stamp "sanitizers: $([ $status -eq 0 ] && echo clean || echo FAILED)"
exit $status

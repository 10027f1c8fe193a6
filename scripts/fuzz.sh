#!/usr/bin/env bash
# Runs posebench's libFuzzer targets (docs/fuzzing.md), built in the `fuzz` preset (clang-14,
# libFuzzer + ASan + UBSan) into build/fuzz/bin/. The `fuzz-ubsan` preset (no ASan; ~20x faster
# for mesh_io_fuzz) builds into build/fuzz-ubsan/bin/: run it with POSEBENCH_FUZZ_BIN=that dir.
#
#   scripts/fuzz.sh                      lists the targets
#   scripts/fuzz.sh TARGET SECONDS [libFuzzer flags...]
#                                        fuzzes one target for SECONDS (e.g. -runs=N to stop earlier)
#   scripts/fuzz.sh --all SECONDS [-j N] fuzzes every target for SECONDS each, N at a time
#                                        (default 2); what the test command (scripts/test.sh) runs;
#                                        targets named in $POSEBENCH_FUZZ_SKIP (space-separated)
#                                        are left out, with a line saying so
#   scripts/fuzz.sh --seeds TARGET       only (re)builds the seed corpus of TARGET
#
# Each run builds what is missing, then writes a fresh seed corpus to build/fuzz/seeds/TARGET/ from
# the installed Debian data packages (assimp-testmodels, glmark2-data), the repository's YAML
# configs and the target's own writers (POSEBENCH_FUZZ_SEEDS: EXR, PNG, PLY/OBJ, model files,
# prediction files, BOP JSON), adds the kept inputs of <module>/testdata/fuzz/TARGET/, and fuzzes
# with the corpus build/fuzz/corpus/TARGET/, which grows from run to run. A finding (crash, leak,
# UB, timeout > 10 s, one allocation > 1 GiB, RSS > 2 GiB, or an error that is not a one-line
# bad-input core::Error) is written to build/fuzz/artifacts/TARGET/ and makes the script exit 1;
# keep it as <module>/testdata/fuzz/TARGET/crash-<hash> once fixed. Logs: build/fuzz/logs/.
set -euo pipefail
cd "$(dirname "$0")/.."
root=$PWD
build=$root/build/fuzz
# POSEBENCH_FUZZ_BIN=DIR runs the executables in DIR (e.g. copies, so that a rebuild does not
# disturb a long run) and builds nothing.
bin=${POSEBENCH_FUZZ_BIN:-$build/bin}

# Target name -> module folder, from the POSEBENCH_FUZZ_TARGET lines of the *_fuzz.cpp files.
declare -A module_of=()
while IFS= read -r line; do
  file=${line%%:*}
  name=$(sed -n 's/^POSEBENCH_FUZZ_TARGET(\([a-z0-9_]*\),.*/\1/p' <<<"${line#*:}")
  [[ -n $name ]] && module_of[$name]=${file%%/*}
done < <(grep -H '^POSEBENCH_FUZZ_TARGET(' -- */*_fuzz.cpp)
mapfile -t targets < <(printf '%s\n' "${!module_of[@]}" | sort)

usage() {
  echo "usage: scripts/fuzz.sh TARGET SECONDS [libFuzzer flags...] | --all SECONDS [-j N] | --seeds TARGET"
  echo "targets:"
  for t in "${targets[@]}"; do
    printf '  %-24s %s\n' "$t" "$(sed -n '1s|^// Fuzz target: \([^)]*)\).*|\1|p' "${module_of[$t]}/$t.cpp")"
  done
}

build_fuzzers() {  # [target...]: configures the fuzz preset once, builds the given targets.
  [[ -n ${POSEBENCH_FUZZ_BIN:-} ]] && return 0
  if [[ ! -f $build/build.ninja ]]; then
    cmake --preset fuzz >/dev/null
  fi
  if (($# > 0)); then
    cmake --build "$build" --target "$@"
  else
    cmake --build --preset fuzz
  fi
}

# Prefixes a file with one selector byte (targets whose first byte picks the format) into $dest.
prefixed() {  # byte file dest
  { printf "\\x$(printf '%02x' "$1")"; cat "$2"; } >"$3"
}

# Small files (<= 32 KiB) of the data packages with one of the given extensions.
package_files() {  # ext...
  local args=() ext
  for ext in "$@"; do args+=(-o -iname "*.$ext"); done
  find /usr/share/assimp/models /usr/share/glmark2/models -type f -size -33k \
    \( -false "${args[@]}" \) 2>/dev/null | sort
}

make_seeds() {  # target: writes build/fuzz/seeds/<target>/
  local t=$1 dir=$build/seeds/$1 f i ext
  rm -rf "$dir"
  mkdir -p "$dir"
  POSEBENCH_FUZZ_WRITE_SEEDS=$dir "$bin/$t" >/dev/null 2>&1 || true
  case $t in
    bvh_fuzz)  # The packages' BVH files cut to their hierarchy and first 3 frames.
      for f in /usr/share/assimp/models/BVH/*.bvh; do
        [[ -f $f ]] || continue
        awk '/^Frames:/ {print "Frames: 3"; n = 1; next}
             n == 1 {print; n = 2; next}
             n >= 2 {if (n++ <= 4) print; next}
             {print}' "$f" | tr -d '\r' >"$dir/$(basename "$f")"
      done ;;
    config_fuzz)  # Every YAML config of the repository.
      i=0
      while IFS= read -r f; do
        [[ $(stat -c %s "$f") -le 32768 ]] && cp "$f" "$dir/$((i++))-$(basename "$f")"
      done < <(git ls-files '*.yaml' '*.yml' 2>/dev/null || find . -name '*.yaml' -not -path './build/*') ;;
    mesh_io_fuzz)  # Selector = index of the extension in core/mesh_io_fuzz.cpp's kExtensions.
      i=0
      for ext in obj ply stl dae zae gltf glb 3ds; do
        while IFS= read -r f; do
          prefixed "$i" "$f" "$dir/$ext-$(basename "$f")"
        done < <(package_files "$ext" | head -n 12)
        i=$((i + 1))
      done ;;
    gltf_body_fuzz)  # Selector 0: .gltf, 1: .glb. simple_skin is the rigged one the tests use.
      while IFS= read -r f; do prefixed 0 "$f" "$dir/gltf-$(basename "$f")"; done \
        < <(find /usr/share/assimp/models/glTF2 -name '*.gltf' -size -33k 2>/dev/null | sort)
      while IFS= read -r f; do prefixed 1 "$f" "$dir/glb-$(basename "$f")"; done \
        < <(find /usr/share/assimp/models/glTF2 -name '*.glb' -size -33k 2>/dev/null | sort) ;;
  esac
  local kept=$root/${module_of[$t]}/testdata/fuzz/$t
  [[ -d $kept ]] && cp "$kept"/* "$dir/" 2>/dev/null || true
  echo "$t: $(find "$dir" -type f | wc -l) seeds in ${dir#$root/}" >&2
}

run_target() {  # target seconds [flags...]
  local t=$1 seconds=$2
  shift 2
  local dict=() d=$root/${module_of[$t]}/testdata/fuzz/$t.dict
  [[ -f $d ]] && dict=(-dict="$d")
  make_seeds "$t"
  mkdir -p "$build/corpus/$t" "$build/artifacts/$t" "$build/logs"
  local log=$build/logs/$t.log status=0 start=$SECONDS supp=$root/${module_of[$t]}/testdata/fuzz/$t.lsan.supp
  [[ -f $supp ]] && export LSAN_OPTIONS=suppressions=$supp
  # The parsers write scratch files under /dev/shm/posebench-fuzz-<pid> (removed at exit).
  "$bin/$t" -max_total_time="$seconds" -timeout=10 -rss_limit_mb=2048 -malloc_limit_mb=1024 \
    -print_final_stats=1 -artifact_prefix="$build/artifacts/$t/" "${dict[@]}" "$@" \
    "$build/corpus/$t" "$build/seeds/$t" >"$log" 2>&1 || status=$?
  local runs
  runs=$(sed -n 's/^stat::number_of_executed_units: *//p' "$log" | tail -n 1)
  if ((status != 0)); then
    echo "$t: FINDING after ${runs:-?} executions (exit $status); input in build/fuzz/artifacts/$t/, log $log:"
    grep -m 1 -E 'ERROR|fuzz finding|SUMMARY' "$log" || tail -n 20 "$log"
    return 1
  fi
  echo "$t: ok, ${runs:-?} executions in $((SECONDS - start)) s, corpus $(find "$build/corpus/$t" -type f | wc -l) files"
}

case ${1:-} in
  "" | -h | --help)
    usage ;;
  --seeds)
    [[ -n ${module_of[${2:-}]:-} ]] || { usage; exit 2; }
    build_fuzzers "$2"
    make_seeds "$2" ;;
  --all)
    seconds=${2:?usage: scripts/fuzz.sh --all SECONDS [-j N]}
    jobs=2
    [[ ${3:-} == -j ]] && jobs=${4:?}
    build_fuzzers
    export -f run_target make_seeds prefixed package_files
    export root build bin
    # Associative arrays do not cross into child shells: pass "target module" pairs.
    run=()
    for t in "${targets[@]}"; do
      if [[ " ${POSEBENCH_FUZZ_SKIP:-} " == *" $t "* ]]; then
        echo "$t: skipped (POSEBENCH_FUZZ_SKIP)" >&2
      else
        run+=("$t")
      fi
    done
    for t in "${run[@]}"; do echo "$t ${module_of[$t]}"; done |
      xargs -P "$jobs" -L 1 bash -c 'declare -A module_of=([$0]=$1); run_target "$0" '"$seconds" ||
      { echo "fuzz.sh --all: at least one target has a finding (see above)" >&2; exit 1; } ;;
  *)
    t=$1
    [[ -n ${module_of[$t]:-} ]] || { echo "unknown target: $t" >&2; usage >&2; exit 2; }
    seconds=${2:?usage: scripts/fuzz.sh TARGET SECONDS}
    shift 2
    build_fuzzers "$t"
    run_target "$t" "$seconds" "$@" ;;
esac

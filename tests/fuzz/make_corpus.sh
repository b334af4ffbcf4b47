#!/bin/bash
# Seeds the corpus of one fuzz target: make_corpus.sh TARGET SOURCE_DIR CORPUS_DIR.
# Inputs come from the repository's model and test files and, when present, from the
# third-party models of ../shared/data (or $AFFORD_SHARED_DATA); they are copied into the
# build folder, never into the repository.
set -euo pipefail
target=$1 source=$2 corpus=$3
shared=${AFFORD_SHARED_DATA:-$source/../shared/data}
mkdir -p "$corpus"
copy() {  # copy FILE...: each into the corpus under a name from its path
  local f
  for f in "$@"; do
    [ -f "$f" ] || continue
    cp "$f" "$corpus/$(echo "$f" | tr '/' '_' | tail -c 200)"
  done
}
find_in() {  # find_in PATTERN...: matching files of the repository and ../shared/data
  local dirs=("$source/core/examples" "$source/docs" "$source/tests")
  [ -d "$shared" ] && dirs+=("$shared")
  local args=() p
  for p in "$@"; do args+=(-o -iname "$p"); done
  find "${dirs[@]}" -type f -size -2M \( "${args[@]:1}" \) 2>/dev/null | sort
}
case $target in
  urdf) mapfile -t files < <(find_in '*.urdf'); copy "${files[@]}" ;;
  srdf) mapfile -t files < <(find_in '*.srdf'); copy "${files[@]}" ;;
  scene) mapfile -t files < <(find_in '*.yaml'); copy "${files[@]}" ;;
  mesh)
    # The first byte of a mesh input picks the extension (tests/fuzz/mesh_fuzz.cpp).
    i=0
    for ext in stl dae obj ply gltf glb off; do
      mapfile -t files < <(find_in "*.$ext" | head -n 40)
      for f in "${files[@]}"; do
        printf "\\x$(printf %02x $i)" | cat - "$f" > "$corpus/${ext}_$(basename "$f" | tr -c 'A-Za-z0-9._-' _)"
      done
      i=$((i + 1))
    done ;;
  project)
    # Project files made by the CLI from the built-in examples.
    afford=${AFFORD_CLI:-$(dirname "$corpus")/../../bin/afford}
    if [ -x "$afford" ]; then
      for ex in pick-place swap flip drawer; do
        "$afford" example "$ex" -o "$corpus/$ex.afford" --force >/dev/null 2>&1 || true
        rm -f "$corpus/$ex.afford-wal" "$corpus/$ex.afford-shm"
      done
    fi ;;
  command_log)
    # A small log of each command kind, as the editor writes it.
    printf '%s' '[{"command":"set-info","parameters":{"name":"cell","summary":"s"}}]' > "$corpus/info.json"
    printf '%s' '[{"command":"set-info","parameters":{"name":"a","summary":""}},{"command":"rename","parameters":{"from":"a","to":"b"}},{"command":"remove","parameters":{"prefix":"b"}}]' > "$corpus/three.json"
    printf '%s' '[{"command":"set-pose","parameters":{"prefix":"p","pose":{"rotation":[1,0,0,0,1,0,0,0,1],"translation":[0,0,0]}}}]' > "$corpus/pose.json"
    printf '%s' '[]' > "$corpus/empty.json" ;;
esac
# libFuzzer wants at least one input.
[ -n "$(ls -A "$corpus")" ] || printf 'x' > "$corpus/seed"

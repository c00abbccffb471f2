#!/usr/bin/env bash
# Interop test: files written by pf_mcap must be accepted by the reference reader @mcap/core.
#   node_interop.sh <deps_dir> <pf-mcap-interop-writer> <read_with_mcap_core.cjs> <work_dir>
# npm packages are installed once into <deps_dir> (inside the build tree) and reused; if that
# install fails (e.g. offline) the test fails loudly instead of passing without checking.
set -u
deps="$1"
writer="$2"
script="$3"
work="$4"
packages=(@mcap/core@2.2.2 @foxglove/wasm-zstd@1.0.1 @foxglove/wasm-lz4@1.0.2 @foxglove/crc@0.0.3)
stamp="$deps/.pf-installed"  # holds the package list of the last successful install

if [ "$(cat "$stamp" 2>/dev/null)" != "${packages[*]}" ]; then
  mkdir -p "$deps"
  echo "installing ${packages[*]} into $deps"
  if ! npm install --prefix "$deps" --no-audit --no-fund --loglevel=error "${packages[@]}"; then
    echo "FAIL: 'npm install ${packages[*]}' into $deps failed (offline or registry unreachable?); cannot run the @mcap/core interop check" >&2
    exit 1
  fi
  echo "${packages[*]}" > "$stamp"
fi

mkdir -p "$work"
status=0
for codec in none zstd lz4; do
  file="$work/interop_$codec.mcap"
  if ! "$writer" "$file" "$codec"; then
    echo "FAIL: $writer could not write $file" >&2
    exit 1
  fi
  node "$script" "$deps" "$file" "$file.expected.json" || status=1
done
exit $status

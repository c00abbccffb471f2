#!/usr/bin/env bash
# Installs the npm packages of the independent-reader test into <deps_dir> (in the build tree,
# never the source tree), once: a stamp holds the package list of the last successful install.
#   node_deps.sh <deps_dir>
set -u
deps="$1"
packages=(@mcap/core@2.2.2 @foxglove/wasm-zstd@1.0.1 @foxglove/omgidl-parser@1.1.0 @foxglove/omgidl-serialization@1.0.3)
stamp="$deps/.pf-installed"
if [ "$(cat "$stamp" 2>/dev/null)" = "${packages[*]}" ]; then exit 0; fi
mkdir -p "$deps"
if ! npm install --prefix "$deps" --no-audit --no-fund --loglevel=error "${packages[@]}" >&2; then
  echo "FAIL: 'npm install ${packages[*]}' into $deps failed (offline or registry unreachable?)" >&2
  exit 1
fi
echo "${packages[*]}" > "$stamp"

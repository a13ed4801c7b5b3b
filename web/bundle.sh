#!/bin/sh
# web/bundle.sh NODE_MODULES OUT_DIR
# The live page bundled with esbuild (from NODE_MODULES, an `npm ci` of package-lock.json) into
# OUT_DIR: app.js (src/main.js and what it imports), app.css, index.html. The one bundling
# command: run by web/CMakeLists.txt and by the image's web stage (docker/Dockerfile).
set -eu
web=$(cd "$(dirname "$0")" && pwd)
modules=${1:?usage: bundle.sh NODE_MODULES OUT_DIR}
out=${2:?usage: bundle.sh NODE_MODULES OUT_DIR}
mkdir -p "$out"
# The sources need not sit beside node_modules: their imports resolve through NODE_PATH.
NODE_PATH=$modules "$modules/.bin/esbuild" "$web/src/main.js" --bundle --minify --format=esm --target=es2020 \
  --log-level=warning --outfile="$out/app.js"
cp "$web/index.html" "$out/index.html"

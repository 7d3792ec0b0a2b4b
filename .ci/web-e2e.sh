#!/usr/bin/env bash
# The app in the browser: build the site (scripts/web.sh build), lint the wasm32 build (clippy on
# the release profile, which reuses the build's dependencies), check the core's tree for the wasm
# target, install headless Chromium (Debian's) and playwright-core (npm), and run
# crates/softbody-web/tests/e2e.mjs (see there). Then frames per second while settling, 10k and
# 100k particles, in Chromium and in the native app under Xvfb in the same run. The native side
# is target/release/softbody when it is built (for figures worth reporting), else the debug build
# the tests made (CI: its frame rates are labelled so). Screenshots and figures are kept in
# target/web-e2e/.
set -euo pipefail
cd "$(dirname "$0")/.."
out=target/web-e2e
mkdir -p "$out"
rm -f "$out"/*.png "$out"/*.txt

bash scripts/web.sh build dist | tee "$out/build.txt"
cargo clippy --release --locked --target wasm32-unknown-unknown -p softbody-web -p softbody-app --lib -- -D warnings

tree=$(cargo tree -p softbody --locked --target wasm32-unknown-unknown --edges normal,build --prefix none)
if grep -E '^(egui|eframe|winit|wgpu|glow|wasm-bindgen|web-sys|js-sys)[ -]' <<<"$tree"; then
  echo "error: for wasm32 the softbody core depends on a GUI or web crate (above)" >&2
  exit 1
fi
echo "web: the core's wasm32 tree has no GUI or web crate ($(wc -l <<<"$tree") crates)"

# What is missing, by command (node may come with its own npm rather than Debian's).
need=""
command -v chromium >/dev/null || need="$need chromium fonts-dejavu-core"
command -v node >/dev/null || need="$need nodejs"
command -v npm >/dev/null || need="$need npm"
# ImageMagick's own `convert` (Debian's, in /usr/bin): a `convert` elsewhere on the PATH may be a
# stand-in that is not ImageMagick.
[ -x /usr/bin/convert ] && /usr/bin/convert -version 2>/dev/null | grep -q ImageMagick ||
  need="$need imagemagick"
command -v Xvfb >/dev/null || need="$need xvfb xauth"
if [ -n "$need" ]; then
  echo "web: installing$need"
  apt-get update -qq
  # shellcheck disable=SC2086
  DEBIAN_FRONTEND=noninteractive apt-get install -y -qq $need >/dev/null
fi
# The pinned version, also where an earlier run's install is kept (CI's build cache keeps target/).
playwright=1.66.0
if ! grep -q "\"version\": \"$playwright\"" "$out/node_modules/playwright-core/package.json" 2>/dev/null; then
  (cd "$out" && npm install --no-audit --no-fund --silent --no-save "playwright-core@$playwright")
fi
export PLAYWRIGHT="$PWD/$out/node_modules/playwright-core/index.mjs"
# The native binary: the release build when there is one, else the tests' debug build.
native=target/release/softbody
build="release build"
if [ ! -x "$native" ] || [ "$native" -ot target/debug/softbody ]; then
  native=target/debug/softbody
  build="debug build"
  [ -x "$native" ] || cargo build --locked -p softbody-app --quiet
fi
# Every example scene, run natively and in the page: the results must be the same bytes.
NATIVE_RESULTS=""
for path in scenes/*.json; do
  s=$(basename "$path" .json)
  "$native" simulate "$path" --out "$out/native-$s.json" --quiet
  NATIVE_RESULTS="$NATIVE_RESULTS,$path=$out/native-$s.json"
done
export NATIVE_RESULTS
# An image to drop on the page: an opaque rectangle on a transparent ground.
/usr/bin/convert -size 48x32 xc:none -fill '#3080d0' -draw 'rectangle 6,6 41,25' "$out/shape.png"
export DROP_IMAGE="$out/shape.png"
node crates/softbody-web/tests/e2e.mjs dist "$out" 10000,100000

# The screenshot after the settle shows the body: many pixels of the particle colour (#f2b134).
magick=/usr/bin/convert
count() { "$magick" "$1" -fuzz 8% -fill black +opaque "$2" -fill white -opaque "$2" -format '%[fx:round(mean*w*h)]' info:; }
body=$(count "$out/web.png" '#f2b134')
glass=$(count "$out/web-3d.png" '#f2b134')
echo "web: particle-coloured pixels in the page's screenshots: $body (2D), $glass (3D)"
[ "$body" -gt 3000 ] || { echo "web: the page's screenshot does not show the body"; exit 1; }
[ "$glass" -gt 3000 ] || { echo "web: the page's 3D screenshot does not show the glass"; exit 1; }

# The native app on the same machine, same sizes, same window size.
display=:96
Xvfb "$display" -screen 0 1024x768x24 -nolisten tcp >"$out/xvfb.log" 2>&1 &
xvfb=$!
trap 'kill $xvfb 2>/dev/null || true' EXIT
sleep 1
: >"$out/native-fps.txt"
for n in 10000 100000; do
  line=$(DISPLAY=$display SOFTBODY_STATE="$PWD/$out/state.json" timeout 60 \
    "$native" --measure-frames 8 --particles "$n" | grep '^measure-frames:')
  echo "$line" | sed -E 's/^measure-frames: ([0-9]+) particles.* fps: ([0-9.]+).*/\1 \2/' >>"$out/native-fps.txt"
done
echo "web: frames per second while settling, 512 × 512 (headless Chromium with SwiftShader WebGL vs the native app's $build under Xvfb with llvmpipe, same run):"
paste "$out/web-fps.txt" "$out/native-fps.txt" | awk '{ printf "  %7d particles: web %6.1f fps, native %6.1f fps\n", $1, $2, $4 }'
echo "web: ok (screenshots in $out/)"

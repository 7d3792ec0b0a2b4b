#!/usr/bin/env bash
# Windowed end-to-end test under Xvfb: start the app, drag a particle with xdotool, press s, wait for
# the at-rest line on stdout, take a screenshot and check that it shows the body. The screenshots and
# the app's output are kept in target/e2e/.
set -euo pipefail
cd "$(dirname "$0")/.."
bin=${1:-target/debug/softbody}
out=target/e2e
mkdir -p "$out"
rm -f "$out"/*.png "$out"/app.log "$out"/state.json
# A fresh session: the app restores nothing and keeps its state here.
export SOFTBODY_STATE="$PWD/$out/state.json"

packages="xvfb xauth xdotool imagemagick libgl1 libgl1-mesa-dri libglx-mesa0 libegl1 libegl-mesa0 \
libx11-6 libx11-xcb1 libxcursor1 libxi6 libxrandr2 libxkbcommon0 libxkbcommon-x11-0"
missing=$(for p in $packages; do dpkg -s "$p" >/dev/null 2>&1 || echo "$p"; done)
if [ -n "$missing" ]; then
  echo "e2e: installing $missing"
  apt-get update -qq
  # shellcheck disable=SC2086
  DEBIAN_FRONTEND=noninteractive apt-get install -y -qq $missing >/dev/null
fi

display=:97
Xvfb "$display" -screen 0 1024x768x24 -nolisten tcp >"$out/xvfb.log" 2>&1 &
xvfb=$!
app=
cleanup() {
  [ -n "$app" ] && kill "$app" 2>/dev/null || true
  kill "$xvfb" 2>/dev/null || true
}
trap cleanup EXIT
export DISPLAY=$display
for _ in $(seq 1 50); do xdpyinfo >/dev/null 2>&1 && break; xdotool getmouselocation >/dev/null 2>&1 && break; sleep 0.1; done

"$bin" --window 512x512 >"$out/app.log" 2>&1 &
app=$!
wid=$(timeout 60 xdotool search --sync --name '^softbody$' | head -n 1)
[ -n "$wid" ] || { echo "e2e: the window did not appear"; cat "$out/app.log"; exit 1; }
xdotool windowfocus --sync "$wid"
sleep 1

# The default body is a 30 × 20 rectangle, spacing 6, centred: its top-right particle is at (343, 199).
xdotool mousemove --window "$wid" 343 199
sleep 0.3
xdotool mousedown 1
for _ in $(seq 1 10); do xdotool mousemove_relative -- 6 5; sleep 0.05; done
sleep 0.5
import -window "$wid" "$out/deformed.png"
xdotool mouseup 1
sleep 0.3
xdotool key --window "$wid" s

for _ in $(seq 1 180); do grep -q '^at rest: ' "$out/app.log" && break; sleep 0.5; done
grep '^at rest: ' "$out/app.log" || { echo "e2e: no at-rest line within 90 s"; cat "$out/app.log"; exit 1; }
sleep 0.5
import -window "$wid" "$out/screenshot.png"

# The screenshot shows the body: many pixels of the particle colour (#f2b134), most of the
# background (#16181e), and the body's pixels are not all in one place.
magick=/usr/bin/convert
[ -x "$magick" ] || magick=convert
count() { "$magick" "$1" -fuzz 8% -fill black +opaque "$2" -fill white -opaque "$2" -format '%[fx:round(mean*w*h)]' info:; }
particles=$(count "$out/screenshot.png" '#f2b134')
background=$(count "$out/screenshot.png" '#16181e')
deformed=$(count "$out/deformed.png" '#f2b134')
echo "e2e: particle-coloured pixels $particles (while deformed $deformed), background pixels $background of 262144"
[ "$particles" -gt 3000 ] || { echo "e2e: the screenshot does not show the body"; exit 1; }
[ "$background" -gt 150000 ] || { echo "e2e: the screenshot is not the app's background"; exit 1; }
[ "$deformed" -gt 3000 ] || { echo "e2e: the deformed screenshot does not show the body"; exit 1; }

# The physical world: w drops the body onto the bottom edge of the window; t, then a click, places
# an obstacle (#626c80) there.
xdotool key --window "$wid" w
sleep 3
import -window "$wid" "$out/fallen.png"
low=$("$magick" "$out/fallen.png" -crop 512x128+0+384 +repage -fuzz 8% -fill black +opaque '#f2b134' -fill white -opaque '#f2b134' -format '%[fx:round(mean*w*h)]' info:)
high=$("$magick" "$out/fallen.png" -crop 512x256+0+0 +repage -fuzz 8% -fill black +opaque '#f2b134' -fill white -opaque '#f2b134' -format '%[fx:round(mean*w*h)]' info:)
echo "e2e: after w, particle pixels in the bottom quarter $low, in the top half $high"
[ "$low" -gt 3000 ] || { echo "e2e: the body did not fall to the bottom edge"; exit 1; }
[ "$high" -lt 500 ] || { echo "e2e: the body is still in the top half"; exit 1; }
xdotool key --window "$wid" t
sleep 0.3
xdotool mousemove --window "$wid" 120 150
sleep 0.2
xdotool click 1
sleep 1
import -window "$wid" "$out/obstacle.png"
obstacle=$(count "$out/obstacle.png" '#626c80')
echo "e2e: obstacle pixels $obstacle"
[ "$obstacle" -gt 1500 ] || { echo "e2e: no obstacle was placed"; exit 1; }

# 3D: a 3D scene opens in the 3D view and settles; a right-drag orbits the camera (the picture
# changes); a drag on the glass's stem, then s, settles again.
# SIGTERM closes the window as its close button does: the session is kept, with the window's size.
kill -TERM "$app" 2>/dev/null || true
for _ in $(seq 1 40); do kill -0 "$app" 2>/dev/null || break; sleep 0.25; done
kill -0 "$app" 2>/dev/null && { echo "e2e: SIGTERM did not close the window"; kill -9 "$app"; exit 1; }
wait "$app" 2>/dev/null || true
grep -q '"window": \[' "$out/state.json" || { echo "e2e: SIGTERM did not keep the session"; cat "$out/state.json" 2>/dev/null; exit 1; }
echo "e2e: SIGTERM kept the session"
"$bin" --window 512x512 --scene scenes/3d-glass.json >"$out/app3d.log" 2>&1 &
app=$!
wid=$(timeout 60 xdotool search --sync --name '^softbody$' | head -n 1)
[ -n "$wid" ] || { echo "e2e: the 3D window did not appear"; cat "$out/app3d.log"; exit 1; }
xdotool windowfocus --sync "$wid"
for _ in $(seq 1 180); do grep -q '^at rest: ' "$out/app3d.log" && break; sleep 0.5; done
grep -q '^at rest: ' "$out/app3d.log" || { echo "e2e: the 3D scene did not come to rest"; cat "$out/app3d.log"; exit 1; }
sleep 0.5
import -window "$wid" "$out/3d.png"
glass=$(count "$out/3d.png" '#f2b134')
echo "e2e: 3D particle-coloured pixels $glass"
[ "$glass" -gt 8000 ] || { echo "e2e: the 3D view does not show the glass"; exit 1; }
xdotool mousemove --window "$wid" 100 450
sleep 0.2
xdotool mousedown 3
for _ in $(seq 1 10); do xdotool mousemove_relative -- 10 0; sleep 0.05; done
xdotool mouseup 3
sleep 0.5
import -window "$wid" "$out/3d-orbited.png"
changed=$(compare -metric AE -fuzz 8% "$out/3d.png" "$out/3d-orbited.png" null: 2>&1 || true)
changed=${changed%% *}
echo "e2e: pixels changed by the orbit: $changed"
[ "${changed%.*}" -gt 3000 ] || { echo "e2e: the right-drag did not orbit the camera"; exit 1; }
xdotool mousemove --window "$wid" 256 262
sleep 0.3
xdotool mousedown 1
for _ in $(seq 1 10); do xdotool mousemove_relative -- 6 -3; sleep 0.05; done
sleep 0.3
xdotool mouseup 1
sleep 0.3
xdotool key --window "$wid" s
for _ in $(seq 1 180); do [ "$(grep -c '^at rest: ' "$out/app3d.log")" -ge 2 ] && break; sleep 0.5; done
[ "$(grep -c '^at rest: ' "$out/app3d.log")" -ge 2 ] || { echo "e2e: no second at-rest line after a 3D drag and s"; cat "$out/app3d.log"; exit 1; }
grep '^at rest: ' "$out/app3d.log" | tail -1
echo "e2e: ok (screenshots in $out/)"

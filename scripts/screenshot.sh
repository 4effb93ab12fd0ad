#!/usr/bin/env bash
# Writes PNGs of the workbench on the demo session (under Xvfb): docs/screenshot.png (light),
# docs/screenshot-dark.png, docs/screenshot-uk.png, and docs/screenshot-imu.png: a 3-run, 6-axis
# IMU session (gyro in deg/s, accel in g, simulated by tests/ui/test_panes) with one pane per
# quantity. Usage: scripts/screenshot.sh [OUTDIR]
source "$(dirname "${BASH_SOURCE[0]}")/common.sh"
install_missing
configure_and_build Release
out="${1:-$ALLANITE_ROOT/docs}"
mkdir -p "$out"
bin="$ALLANITE_BUILD/bin/allanite"
# A private settings folder, so the screenshots do not depend on (or change) the user's settings.
export XDG_CONFIG_HOME
XDG_CONFIG_HOME="$(mktemp -d)"
trap 'rm -rf "$XDG_CONFIG_HOME"' EXIT
shoot() {
  xvfb-run -a -s "-screen 0 1600x1000x24" "$bin" --screenshot "$1" --size 1500x950 "${@:2}"
}
shoot "$out/screenshot.png" --theme light --language en
shoot "$out/screenshot-dark.png" --theme dark --language en
shoot "$out/screenshot-uk.png" --theme light --language uk
# The real-shaped session: the panes test builds it, opens it in the real window and saves the grab.
cmake --build "$ALLANITE_BUILD" --target test_panes --parallel 2
ALLANITE_SCREENSHOT_DIR="$out" xvfb-run -a -s "-screen 0 1600x1000x24" "$ALLANITE_BUILD/tests/test_panes" \
  screenshotWhenAsked
echo "screenshots in $out"

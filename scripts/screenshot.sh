#!/usr/bin/env bash
# Writes PNGs of the workbench on the demo session (under Xvfb): docs/screenshot.png (light),
# docs/screenshot-dark.png, docs/screenshot-uk.png. Usage: scripts/screenshot.sh [OUTDIR]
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
echo "screenshots in $out"

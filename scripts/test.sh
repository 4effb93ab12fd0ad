#!/usr/bin/env bash
# Installs what is missing, builds, and runs the whole ctest suite headless.
# Without arguments: the default suite (labels bench, soak and fuzz excluded).
# With arguments they go to ctest instead of that filter (e.g. -L soak, -R Import).
source "$(dirname "${BASH_SOURCE[0]}")/common.sh"
install_missing
configure_and_build Release
export QT_QPA_PLATFORM=offscreen
cd "$ALLANITE_BUILD"
if [ $# -eq 0 ]; then
  set -- -LE 'bench|soak|fuzz'
fi
ctest --output-on-failure --parallel "$(nproc)" "$@"

#!/usr/bin/env bash
# Installs what is missing, builds, and runs the whole ctest suite headless.
# Extra arguments go to ctest (e.g. -L core, -R Import).
source "$(dirname "${BASH_SOURCE[0]}")/common.sh"
install_missing
configure_and_build Release
export QT_QPA_PLATFORM=offscreen
cd "$ALLANITE_BUILD"
ctest --output-on-failure --parallel "$(nproc)" -LE 'bench|soak|fuzz' "$@"

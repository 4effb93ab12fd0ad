#!/usr/bin/env bash
# Installs what is missing, builds, and runs the whole ctest suite headless.
# Without arguments: the default suite (labels bench, soak and fuzz excluded).
# With arguments they go to ctest instead of that filter (e.g. -L soak, -R Import), run once.
# Without, the default suite runs twice: in the environment locale and under de_DE.UTF-8.
source "$(dirname "${BASH_SOURCE[0]}")/common.sh"
install_missing
configure_and_build Release
export QT_QPA_PLATFORM=offscreen
cd "$ALLANITE_BUILD"
if [ $# -gt 0 ]; then
  exec ctest --output-on-failure --parallel "$(nproc)" "$@"
fi
ctest --output-on-failure --parallel "$(nproc)" -LE 'bench|soak|fuzz'
# Results must not depend on the process locale (docs/input-cases.md, item 14): the whole suite again
# under a decimal-comma locale.
echo "allanite: the suite again under LANG=de_DE.UTF-8"
LANG=de_DE.UTF-8 LC_ALL=de_DE.UTF-8 ctest --output-on-failure --parallel "$(nproc)" -LE 'bench|soak|fuzz'

#!/usr/bin/env bash
# Installs what is missing, builds, and starts the workbench (demo session unless files are given).
source "$(dirname "${BASH_SOURCE[0]}")/common.sh"
install_missing
configure_and_build Release
exec "$ALLANITE_BUILD/bin/allanite" "$@"

#!/usr/bin/env bash
# Installs what is needed, builds every preset and runs all the tests (what CI runs).
exec "$(dirname "$0")/../.ci/run" "$@"

#!/usr/bin/env bash
# A run with bodies writes bodies.csv and a bodies.pvd surface series that VTK reads, and its
# summary lists every body with its draft and the draft Archimedes predicts.
set -eu
buoy=$1 python=$2
dir=$(mktemp -d)
trap 'rm -rf "$dir"' EXIT
"$buoy" run tests/scenes/small_bodies.json --duration 0.1 --out "$dir" --quiet
grep -q '"status": "completed"' "$dir/summary.json"
grep -q '"expected_draft"' "$dir/summary.json"
"$python" tests/cli/check_bodies.py "$dir" 2
"$python" tests/cli/check_vtk.py "$dir" --min-frames 3

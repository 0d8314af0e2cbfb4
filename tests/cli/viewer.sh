#!/usr/bin/env bash
# The real-time viewer under Xvfb with Mesa's software renderer: the design's keys are sent
# with xdotool and their effects read back from the viewer's own screenshots (S) and its
# status file. Also: with no display, `buoy view` says so in one line and points to --render.
set -eu
buoy=$1 python=$2
dir=$(mktemp -d)
trap 'rm -rf "$dir"' EXIT

status=0
env -u DISPLAY -u WAYLAND_DISPLAY "$buoy" view scenes/ball_drop.json 2> "$dir/err" || status=$?
test $status -ne 0 && test "$(wc -l < "$dir/err")" -eq 1 && grep -q -- "--render" "$dir/err" ||
    { echo "no display: exit $status"; cat "$dir/err"; exit 1; }

xvfb-run -a -s "-screen 0 1280x800x24 -nolisten tcp" \
    tests/cli/viewer_session.sh "$buoy" "$python" "$dir"

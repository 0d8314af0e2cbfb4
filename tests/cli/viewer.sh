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

# Bad input before any window: a missing scene, a bad size or view; one line, exit 2.
for args in "no/such.json" "scenes/ball_drop.json --size 10x10" "scenes/ball_drop.json --view fancy"; do
    status=0
    # shellcheck disable=SC2086
    env -u DISPLAY "$buoy" view $args 2> "$dir/err" || status=$?
    test $status -eq 2 && test "$(wc -l < "$dir/err")" -eq 1 ||
        { echo "view $args: exit $status"; cat "$dir/err"; exit 1; }
done
env -u DISPLAY "$buoy" view no/such.json 2>&1 | grep -q "no/such.json: cannot open scene file" ||
    { echo "view no/such.json: the message does not name the file"; exit 1; }

xvfb-run -a -s "-screen 0 1280x800x24 -nolisten tcp" \
    tests/cli/viewer_session.sh "$buoy" "$python" "$dir"

#!/usr/bin/env bash
# Runs a command and then prints how long it took: make test's time per build tree and per
# test run. Usage: scripts/timed.sh LABEL COMMAND...
label=$1
shift
start=$(date +%s)
"$@"
code=$?
echo "make: $label: $(( $(date +%s) - start )) s$([ $code -ne 0 ] && echo " (failed, exit $code)")"
exit $code

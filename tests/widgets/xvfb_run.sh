#!/usr/bin/env bash
# Runs a command under its own Xvfb server, so the GUI tests need no display
# (DISPLAY may be unset). Xvfb picks a free display itself (-displayfd), so
# tests run side by side; the server is killed afterwards.
set -u
fifo=$(mktemp -u /tmp/caldem-xvfb.XXXXXX)
mkfifo "$fifo"
Xvfb -displayfd 3 -screen 0 1920x1200x24 -nolisten tcp 3>"$fifo" >/dev/null 2>&1 &
xvfb_pid=$!
trap 'kill "$xvfb_pid" 2>/dev/null; wait "$xvfb_pid" 2>/dev/null; rm -f "$fifo"' EXIT
read -r -t 20 display <"$fifo" || { echo "xvfb_run.sh: Xvfb did not start" >&2; exit 1; }
export DISPLAY=":${display}"
export QT_QPA_PLATFORM=xcb
"$@"

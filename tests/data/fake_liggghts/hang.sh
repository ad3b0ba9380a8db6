#!/bin/sh
# A stand-in for liggghts that never finishes.
echo "LIGGGHTS (Version LIGGGHTS-PUBLIC 3.8.0, compiled 2022-01-26-19:42:32 by buildd, git commit unknown)"
[ "$1" = "-h" ] && exit 0  # the version probe
sleep 60

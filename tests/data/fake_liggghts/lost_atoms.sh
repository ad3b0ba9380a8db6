#!/bin/sh
# A stand-in for liggghts that fails the way LIGGGHTS does when grains escape.
echo "LIGGGHTS (Version LIGGGHTS-PUBLIC 3.8.0, compiled 2022-01-26-19:42:32 by buildd, git commit unknown)"
echo "ERROR: Lost atoms: original 98 current 97 (../thermo.cpp:398)"
exit 1

#!/bin/sh
# A stand-in for liggghts whose integration blew up.
echo "LIGGGHTS (Version LIGGGHTS-PUBLIC 3.8.0, compiled 2022-01-26-19:42:32 by buildd, git commit unknown)"
echo "    Step    Atoms         KinEng  bedtop"
echo "    1000       98            nan     nan "
exit 0

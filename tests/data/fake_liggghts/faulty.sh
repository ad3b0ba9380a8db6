#!/bin/sh
# A stand-in for liggghts that runs the real one and, at the invocations a test planned, fails
# part-way through one of the ways LIGGGHTS runs fail (tests/unit/test_faults.cpp).
#   GRAINCAL_REAL_LIGGGHTS  the real binary
#   GRAINCAL_FAULT_PLAN     "N:KIND:MS ..." : the N-th deck run (1-based, in order of first run;
#                           the version probe does not count) fails with KIND after MS
#                           milliseconds of the real run
#   GRAINCAL_FAULT_STATE    a folder shared by all runs of one test: the decks seen (by checksum
#                           of in.deck), and those that failed with their kind
#   GRAINCAL_FAULT_LOG      a line per run: "start SUM", "end SUM ok|KIND"
# KIND is crash (killed by SIGSEGV), hang (never ends), error (an ERROR: line), lost (lost
# atoms) or nan (a NaN in the thermo output). A deck that failed with error, lost or nan fails
# so again on every run, as LIGGGHTS would; one that crashed or hung runs normally the next time.
real=${GRAINCAL_REAL_LIGGGHTS:-/usr/bin/liggghts}
[ "$1" = "-h" ] && exec "$real" "$@"
state=$GRAINCAL_FAULT_STATE
log=${GRAINCAL_FAULT_LOG:-/dev/null}
sum=$(cksum < in.deck | cut -d' ' -f1)
echo "start $sum" >> "$log"

kind=""
delay_ms=0
n=0
if [ -f "$state/deck.$sum" ]; then
  read -r kind delay_ms < "$state/deck.$sum"
  case $kind in crash|hang) kind="" ;; esac
elif mkdir "$state/seen.$sum" 2>/dev/null; then
  # A deck's first run takes the next number (mkdir is atomic: parallel runs get distinct ones).
  n=1
  while ! mkdir "$state/run.$n" 2>/dev/null; do n=$((n + 1)); done
  for entry in $GRAINCAL_FAULT_PLAN; do
    if [ "${entry%%:*}" = "$n" ]; then
      rest=${entry#*:}
      kind=${rest%%:*}
      delay_ms=${rest#*:}
      echo "$kind $delay_ms" > "$state/deck.$sum"
    fi
  done
fi

"$real" "$@" &
pid=$!
trap 'kill -TERM $pid 2>/dev/null; exit 143' TERM INT
if [ -z "$kind" ]; then
  wait $pid
  rc=$?
  echo "end $sum ok" >> "$log"
  exit $rc
fi

sleep "$(awk "BEGIN { print $delay_ms / 1000 }")" &
wait $!
kill -KILL $pid 2>/dev/null
wait $pid 2>/dev/null
echo "end $sum $kind" >> "$log"
# The killed run may have left half a line: LIGGGHTS's own messages start on a line of their own.
echo
case $kind in
  crash) trap - TERM INT; kill -SEGV $$ ;;
  hang) sleep 3600 & wait $! ;;
  error) echo "ERROR: Fix wall/gran: fault injected (tests/data/fake_liggghts/faulty.sh)"; exit 1 ;;
  lost) echo "ERROR: Lost atoms: original 98 current 97 (../thermo.cpp:398)"; exit 1 ;;
  nan)
    echo "    Step    Atoms         KinEng  bedtop"
    echo "    1000       98            nan     nan "
    exit 0 ;;
esac
exit 2

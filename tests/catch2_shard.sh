#!/usr/bin/env bash
# tests/catch2_shard.sh BINARY SPEC SHARDS INDEX: run, in one process, the Catch2 cases of BINARY that match
# SPEC and stand at a position INDEX modulo SHARDS in its list (Catch2 2.x, Debian 12's, has no --shard-count).
# The Makefile's test tiers run the shards side by side; together they run every case SPEC selects once.
set -euo pipefail
binary=$1 spec=$2 shards=$3 index=$4
names=$(mktemp)
trap 'rm -f "$names"' EXIT
# -f: one test name per line, matched whole once a backslash escapes the spec's special characters , [ ] \
# (a Catch2 2.x listing exits with the number of cases it listed, hence the `|| true`; an empty list is refused
# below, since -f with no names would run every case)
{ "$binary" --list-test-names-only "$spec" || true; } \
  | awk -v n="$shards" -v i="$index" 'NF { if (k++ % n == i) { gsub(/[\\,\[\]]/, "\\\\&"); print } }' > "$names"
[ -s "$names" ] || { echo "catch2_shard.sh: no case of $binary matches $spec at shard $index of $shards" >&2; exit 2; }
"$binary" -f "$names"

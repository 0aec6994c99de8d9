#!/bin/sh
# Runs a command in a new network namespace whose only interface is loopback (root or user namespaces needed).
# Tests that start participants of other DDS vendors run through this, so that no default transport of theirs
# can ever reach a real network.
exec unshare -n sh -c 'ip link set lo up && exec "$@"' sh "$@"

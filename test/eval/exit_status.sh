#!/bin/sh
# Runs a command and prints its exit status after its output, so that a ctest pass expression can
# check both the message and that the command failed:  exit_status.sh COMMAND [ARGS...]
"$@"
echo "exit status $?"

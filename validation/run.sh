#!/bin/sh
# validation/run.sh: `make validate`.  Prints the validation report (TSV
# tables, validation/report.py) on stdout; BIN names the whirl program.
set -e
exec /usr/bin/python3 "$(dirname "$0")/report.py" --whirl "${BIN:-bin/whirl}"

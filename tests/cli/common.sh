# Shared by the shell tests of tests/cli and tests/install (sourced after exe and src are
# set): a temporary folder removed at exit (a script that must also clean up after a signal
# sets its own trap after this), a failure counter with its reports, and the skip (exit 77)
# where gnuplot is missing.
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
fail=0
no() { echo "FAIL $*"; fail=1; }
ok() { echo "ok   $1"; }
bad() { echo "FAIL $1"; fail=1; }
need_gnuplot() { # what the test would check without it
    if ! command -v gnuplot >/dev/null 2>&1; then
        echo "SKIP: gnuplot is not installed (tools/setup installs gnuplot-nox): $1"
        exit 77
    fi
}

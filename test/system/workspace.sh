# Sourced by the system tests with $root set: puts the installed workspace on PATH (colcon test does not do
# that for this package, whose components are only test dependencies).
set +u
# shellcheck disable=SC1091
. "$root/install/setup.bash"
set -u

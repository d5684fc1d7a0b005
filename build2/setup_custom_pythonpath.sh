#!/usr/bin/env sh
# generated from dynamic_reconfigure/cmake/setup_custom_pythonpath.sh.in

PYTHONPATH=/work/main/build2/devel/lib/python3/dist-packages:$PYTHONPATH
exec /usr/bin/python3 "$@"

#!/usr/bin/env bash
# cmake/SsdragInstallPython.cmake, run as `cmake --install` runs it, for a module directory relative to the
# prefix (the default) and an absolute one (a venv's site-packages, outside the prefix): the installed
# ssdrag.py loads the prefix's library and plot_model.py imports the installed module, without PYTHONPATH or
# SSDRAG_LIBRARY pointing anywhere else.
#   test_python_install.sh CMAKE SOURCE_DIR LIBRARY_FILE SONAME PYTHON WORK_DIR
set -euo pipefail
cmake=$1 source=$2 library=$3 soname=$4 python=$5 work=$6
rm -rf "$work" && mkdir -p "$work/stage"
for case in relative absolute; do
  prefix=$work/$case/prefix
  mkdir -p "$prefix/lib"
  ln -s "$library" "$prefix/lib/$soname"  # the library as the install puts it
  if [[ $case == relative ]]; then module_dir=lib/python3/dist-packages; found=$prefix/$module_dir
  else module_dir=$work/$case/venv/lib/python3/site-packages; found=$module_dir; fi
  "$cmake" -DCMAKE_INSTALL_PREFIX="$prefix" -DSSDRAG_PY_SOURCE_DIR="$source/closure/python" \
    -DSSDRAG_PY_STAGE_DIR="$work/stage" -DSSDRAG_PY_MODULE_DIR="$module_dir" -DSSDRAG_PY_LIBRARY_DIR=lib \
    -DSSDRAG_PY_SCRIPT_DIR=share/ssdrag/python -DSSDRAG_PY_SONAME="$soname" \
    -P "$source/cmake/SsdragInstallPython.cmake" > "$work/$case.log"
  loaded=$(cd / && env -u SSDRAG_LIBRARY -u LD_LIBRARY_PATH PYTHONPATH="$found" "$python" -c \
    'import ssdrag; print(ssdrag._lib._name)')
  if [[ $(realpath "$loaded") != $(realpath "$library") ]]; then
    echo "python install ($case): ssdrag.py in $found loaded $loaded, not the prefix's $prefix/lib/$soname" >&2
    exit 1
  fi
  if ! names=$(cd / && env -u SSDRAG_LIBRARY -u LD_LIBRARY_PATH -u PYTHONPATH "$python" \
      "$prefix/share/ssdrag/python/plot_model.py" --help 2>&1); then
    echo "python install ($case): the installed plot_model.py does not run: $names" >&2
    exit 1
  fi
  [[ -x $prefix/share/ssdrag/python/plot_model.py ]] || { echo "plot_model.py not executable ($case)" >&2; exit 1; }
done
echo "python install: ssdrag.py loads the prefix's library and plot_model.py finds the module (relative and absolute module directories)"

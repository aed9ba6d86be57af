#!/usr/bin/env bash
# run_consumer.sh MODE BUILD_DIR PROJECT_DIR WORK_DIR CMAKE CC CXX FC [PKG_CONFIG]
# Installs the build into WORK_DIR/prefix and builds the outside project PROJECT_DIR against it, then runs
# its programs (each checks its results and exits non-zero on a wrong one):
#   MODE find_package  with find_package(ssdrag CONFIG) (C++, C, Fortran), and the installed ssdrag-closure
#   MODE pkgconfig     with pkg-config: ssdrag (C, and C++ with -std=c++20) and ssdrag-fortran (Fortran);
#                      exits 77 (CTest: skipped) when there is no pkg-config
#   MODE pkgconfig_static  the same with `pkg-config --static` (for a static build: libssdrag.a)
# find_package also builds the project as a C-only and as a Fortran-only code (linked without the C++ compiler).
set -euo pipefail
mode=$1 build=$2 project=$3 work=$4 cmake=$5 cc=$6 cxx=$7 fc=$8 pkg_config=${9:-}

if [[ $mode == pkgconfig* ]]; then
  if [[ -z $pkg_config || ! -x $pkg_config ]]; then
    pkg_config=$(command -v pkg-config || command -v pkgconf || true)
  fi
  if [[ -z $pkg_config ]]; then
    echo "consumer: SKIPPED: no pkg-config found (Debian package pkgconf); the pkg-config builds were not tested"
    exit 77
  fi
fi

rm -rf "$work" && mkdir -p "$work"
prefix=$work/prefix
"$cmake" --install "$build" --prefix "$prefix" > "$work/install.log"

case $mode in
  find_package)
    # find_package(ssdrag CONFIG REQUIRED) + target_link_libraries(app PRIVATE ssdrag::closure / ssdrag::fortran)
    "$cmake" -S "$project" -B "$work/build" -DCMAKE_PREFIX_PATH="$prefix" -DCMAKE_BUILD_TYPE=Release \
      -DCMAKE_C_COMPILER="$cc" -DCMAKE_CXX_COMPILER="$cxx" -DCMAKE_Fortran_COMPILER="$fc" > "$work/configure.log"
    "$cmake" --build "$work/build" > "$work/build.log"
    "$work/build/consumer_cpp"
    "$work/build/consumer_c"
    "$work/build/consumer_fortran"
    for lang in C Fortran; do
      [[ $lang == C ]] && compiler=$cc || compiler=$fc
      "$cmake" -S "$project" -B "$work/build_$lang" -DCMAKE_PREFIX_PATH="$prefix" -DCMAKE_BUILD_TYPE=Release \
        -DSSDRAG_CONSUMER_LANGUAGES=$lang -DCMAKE_${lang}_COMPILER="$compiler" > "$work/configure_$lang.log"
      "$cmake" --build "$work/build_$lang" > "$work/build_$lang.log"
    done
    "$work/build_C/consumer_c"
    "$work/build_Fortran/consumer_fortran"
    # a component ssdrag does not have is refused, naming the ones it has
    mkdir -p "$work/bad_component"
    printf '%s\n' 'cmake_minimum_required(VERSION 3.25)' 'project(bad_component LANGUAGES NONE)' \
      'find_package(ssdrag 0.2 CONFIG REQUIRED COMPONENTS closure solver)' > "$work/bad_component/CMakeLists.txt"
    if "$cmake" -S "$work/bad_component" -B "$work/bad_component/build" -DCMAKE_PREFIX_PATH="$prefix" \
        > "$work/bad_component.log" 2>&1; then
      echo "consumer: find_package(ssdrag COMPONENTS closure solver) succeeded" >&2
      exit 1
    fi
    if ! tr -s ' \n' ' ' < "$work/bad_component.log" \
        | grep -q "ssdrag has no component 'solver' (its components: closure, fortran)"; then
      echo "consumer: find_package(ssdrag COMPONENTS closure solver) failed without naming the components:" >&2
      cat "$work/bad_component.log" >&2
      exit 1
    fi
    # installed programs find the library through their runtime path, without LD_LIBRARY_PATH
    env -u LD_LIBRARY_PATH "$prefix/bin/ssdrag-closure" eval --alpha-s 0.16 --alpha-b 0.05 --slip 0.5 --delta 3e-3 \
      > "$work/eval.txt"
    grep -q "K_cg" "$work/eval.txt"
    # the installed Python module finds the installed library by itself (no SSDRAG_LIBRARY, no LD_LIBRARY_PATH)
    # and gives ssdrag-closure's K_cg (eval's default mixture); a static install has no library for it
    module=$(find "$prefix" -name ssdrag.py -path "*-packages/*" | head -n 1)
    python_note="no Python module (a static install)"
    if compgen -G "$prefix/lib*/libssdrag.so*" > /dev/null || compgen -G "$prefix/lib/*/libssdrag.so*" > /dev/null; then
      if [[ -z $module ]]; then
        echo "consumer: ssdrag.py was not installed" >&2
        exit 1
      fi
      python=$(command -v /usr/bin/python3 || command -v python3)
      k_cli=$(awk '/^K_cg/ {print $3}' "$work/eval.txt")
      env -u LD_LIBRARY_PATH -u SSDRAG_LIBRARY PYTHONPATH="$(dirname "$module")" "$python" -c "
import ssdrag
m = ssdrag.Mixture(5e-4, 2.5e-3, 2500.0, 2500.0, 0.95, 0.15)
K = ssdrag.corrected(ssdrag.default_model(), m, 0.16, 0.05, 0.5, 3e-3)[0]
assert K == float('$k_cli'), f'installed ssdrag.py: K_cg {K!r}, ssdrag-closure eval $k_cli'
"
      python_note="installed ssdrag.py loads the installed library"
    elif [[ -n $module ]]; then
      echo "consumer: ssdrag.py installed without a shared library to load" >&2
      exit 1
    fi
    echo "consumer: find_package builds (C++, C, Fortran; C alone, Fortran alone) ran; installed ssdrag-closure runs;" \
      "$python_note"
    ;;
  pkgconfig | pkgconfig_static)
    # The way a Makefile-built solver would: cc/c++/gfortran ... $(pkg-config --cflags --libs ...)
    # the .pc files find the prefix from their own location: a prefix moved after the install still works
    mv "$prefix" "$work/moved_prefix"
    prefix=$work/moved_prefix
    export PKG_CONFIG_PATH="$prefix/lib/pkgconfig:$prefix/lib/x86_64-linux-gnu/pkgconfig"
    pc_args=(--cflags --libs)
    [[ $mode == pkgconfig_static ]] && pc_args+=(--static)  # libssdrag.a: its dependencies follow it
    libdir=$("$pkg_config" --variable=libdir ssdrag)
    pcdir=$("$pkg_config" --variable=pcfiledir ssdrag)
    if [[ $(realpath "$libdir") != $(realpath "$pcdir/..") ]]; then
      echo "consumer: ssdrag.pc: libdir $libdir is not the directory of pkgconfig/ ($pcdir)" >&2
      exit 1
    fi
    # libdir is ${pcfiledir}/../../lib, as written; pkgconf --define-prefix gives the normalised path
    if defined=$("$pkg_config" --define-prefix --variable=libdir ssdrag 2> /dev/null) \
        && [[ $defined == *"/../"* || $(realpath "$defined") != $(realpath "$pcdir/..") ]]; then
      echo "consumer: ssdrag.pc: pkg-config --define-prefix gives libdir $defined, not $pcdir/.. normalised" >&2
      exit 1
    fi
    rpath=-Wl,-rpath,$libdir  # the scratch prefix is not on the loader's path
    # shellcheck disable=SC2046  # the flags are meant to split
    "$cc" -std=c99 -Wall -Wextra -pedantic -Werror "$project/consumer.c" $("$pkg_config" "${pc_args[@]}" ssdrag) \
      "$rpath" -lm -o "$work/consumer_c"
    "$work/consumer_c"
    # the C++ headers need C++20 (std::span); ssdrag.pc serves C too, so the standard is the caller's flag
    # shellcheck disable=SC2046
    "$cxx" -std=c++20 -Wall -Wextra -pedantic -Werror "$project/consumer.cpp" \
      $("$pkg_config" "${pc_args[@]}" ssdrag) "$rpath" -o "$work/consumer_cpp"
    "$work/consumer_cpp"
    # ssdrag-fortran: -I to the directory of ssdrag.mod, -lssdrag_fortran and (Requires: ssdrag) -lssdrag
    # shellcheck disable=SC2046
    "$fc" -std=f2008 -Wall -Werror "$project/consumer.f90" \
      $("$pkg_config" "${pc_args[@]}" ssdrag-fortran) "$rpath" -o "$work/consumer_fortran"
    "$work/consumer_fortran"
    echo "consumer: pkg-config builds ran: C and C++ with ssdrag, Fortran with ssdrag-fortran ($pkg_config ${pc_args[*]})"
    ;;
  *)
    echo "run_consumer.sh: unknown mode '$mode' (find_package, pkgconfig or pkgconfig_static)" >&2
    exit 2
    ;;
esac

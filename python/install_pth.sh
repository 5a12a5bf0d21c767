#!/usr/bin/env bash
# Makes `import ehsctl` work without PYTHONPATH, where asked: writes ehsctl.pth, one line naming
# BUILD_DIR/python (where the module is built), into a site-packages directory. Python reads
# .pth files at start-up, so a rebuild needs nothing more. Run by scripts/build.sh.
#   bash python/install_pth.sh BUILD_DIR
# Where, by EHS_PTH (scripts/build.sh --pth=MODE sets it):
#   auto (default)  the active virtual environment ($VIRTUAL_ENV) when there is one and its
#                   python is of the module's ABI; otherwise nothing is written, and it prints
#                   how to import (PYTHONPATH, or pip install into a venv)
#   venv            the active virtual environment, or fail
#   user            the user site-packages of the python3 the module was built for
#                   (~/.local/lib/python3.X/site-packages)
#   system          what this script did before: the site-packages of the python3 the module
#                   was built for (as root on Debian, /usr/local/lib/python3.X/dist-packages),
#                   and of another python3 of the same ABI on PATH, lending it the numpy of
#                   the first when it has none
#   off             nothing
# It never writes outside the active virtual environment unless EHS_PTH says so.
set -euo pipefail
build=${1:?usage: install_pth.sh BUILD_DIR}
mode=${EHS_PTH:-auto}
cache="$build/CMakeCache.txt"
grep -q '^EHS_PYTHON:BOOL=ON$' "$cache" 2>/dev/null || exit 0
module_dir=$(cd "$build/python" && pwd)
built_for=$(sed -n 's/^Python3_EXECUTABLE:[A-Z]*=//p' "$cache")

abi() { "$1" -c 'import sysconfig; print(sysconfig.get_config_var("EXT_SUFFIX"))'; }

# Writes ehsctl.pth into directory $1 (lines: the module directory, then any extra directories
# given as $2...) and prints the file; returns 1 when the directory cannot be written.
write_pth() {
  local dir=$1; shift
  local content
  content=$(printf '%s\n' "$module_dir" "$@")
  mkdir -p "$dir" 2>/dev/null && [ -w "$dir" ] || return 1
  if [ "$(cat "$dir/ehsctl.pth" 2>/dev/null)" != "$content" ]; then
    printf '%s\n' "$content" > "$dir/ehsctl.pth"
  fi
  echo "$dir/ehsctl.pth"
}

site_of() { "$1" -c 'import site; print(site.getsitepackages()[0])'; }
user_site_of() { "$1" -c 'import site; print(site.getusersitepackages() if site.ENABLE_USER_SITE else "")'; }

# Writes ehsctl.pth for interpreter $1 into its site-packages, else its user site (the old
# behaviour, EHS_PTH=system).
install_for() {
  local py=$1 dir; shift
  for dir in $(site_of "$py") $(user_site_of "$py"); do
    write_pth "$dir" "$@" && return 0
  done
  return 1
}

how_to_import() {
  echo "ehsctl: the Python module is $module_dir/ehsctl$(abi "$built_for"); to import it:"
  echo "  PYTHONPATH=$module_dir $built_for ...           # this build, as it is"
  echo "  python3 -m venv --system-site-packages .venv && EHS_BUILD_DIR=$build .venv/bin/pip install --no-build-isolation .   # installed"
  echo "  (or, with a virtual environment active, bash scripts/build.sh writes ehsctl.pth into it;"
  echo "   EHS_PTH=user bash scripts/build.sh writes it into your user site-packages)"
}

# Notes an ehsctl.pth that an earlier scripts/build.sh left in a system site-packages.
note_old_pth() {
  local py dir
  for py in "$built_for" "$(command -v python3 || true)"; do
    [ -n "$py" ] || continue
    dir=$(site_of "$py" 2>/dev/null) || continue
    if [ -f "$dir/ehsctl.pth" ]; then
      echo "ehsctl: note: $dir/ehsctl.pth, which an earlier scripts/build.sh wrote, still puts" \
           "$(head -n 1 "$dir/ehsctl.pth") on the path of $py; remove it if that is not wanted" >&2
    fi
  done
}

into_venv() {
  local vpy="${VIRTUAL_ENV:-}/bin/python" dir pth
  if [ -z "${VIRTUAL_ENV:-}" ] || [ ! -x "$vpy" ]; then
    return 1
  fi
  if [ "$(abi "$vpy")" != "$(abi "$built_for")" ]; then
    echo "ehsctl: the active virtual environment $VIRTUAL_ENV is of another Python ($(abi "$vpy"));" \
         "the module is built for $built_for ($(abi "$built_for")): no ehsctl.pth written" >&2
    return 1
  fi
  dir=$(site_of "$vpy")
  pth=$(write_pth "$dir") || { echo "ehsctl: cannot write $dir" >&2; return 1; }
  echo "ehsctl: import ehsctl works in the virtual environment $VIRTUAL_ENV ($pth -> $module_dir)"
  if ! "$vpy" -c 'import numpy' 2>/dev/null; then
    echo "ehsctl: note: $VIRTUAL_ENV has no numpy, which ehsctl needs; create it with" \
         "--system-site-packages to see Debian's python3-numpy" >&2
  fi
}

case "$mode" in
  auto)
    if ! into_venv; then
      how_to_import
      note_old_pth
    fi
    ;;
  venv)
    into_venv || { echo "ehsctl: EHS_PTH=venv, but no usable virtual environment is active (VIRTUAL_ENV)" >&2; exit 1; }
    ;;
  user)
    dir=$(user_site_of "$built_for")
    if [ -n "$dir" ] && pth=$(write_pth "$dir"); then
      echo "ehsctl: import ehsctl works in $built_for and other Python $("$built_for" -c 'import sys; print("%d.%d" % sys.version_info[:2])') interpreters of this user ($pth -> $module_dir)"
    else
      echo "ehsctl: cannot write the user site-packages of $built_for" >&2
      how_to_import
      exit 1
    fi
    ;;
  system)
    if pth=$(install_for "$built_for"); then
      echo "ehsctl: import ehsctl works in $built_for ($pth -> $module_dir)"
    else
      echo "ehsctl: cannot write a site-packages directory of $built_for; use PYTHONPATH=$module_dir" >&2
    fi
    on_path=$(command -v python3 || true)
    if [ -n "$on_path" ]; then
      real_on_path=$("$on_path" -c 'import sys; print(sys.executable)')
      real_built_for=$("$built_for" -c 'import sys; print(sys.executable)')
      if [ "$real_on_path" != "$real_built_for" ] && [ "$(abi "$real_on_path")" = "$(abi "$built_for")" ]; then
        if "$real_on_path" -c 'import numpy' 2>/dev/null; then
          pth=$(install_for "$real_on_path") && echo "ehsctl: import ehsctl works in $real_on_path too ($pth)"
        else
          # python3 on PATH (pyenv, say) has no numpy: lend it the numpy of the interpreter the
          # module was built for (Debian's python3-numpy; same ABI), appended after its own paths.
          numpy_dir=$("$built_for" -c 'import numpy, os; print(os.path.dirname(os.path.dirname(numpy.__file__)))')
          if pth=$(install_for "$real_on_path" "$numpy_dir"); then
            if "$real_on_path" -c 'import ehsctl' 2>/dev/null; then
              echo "ehsctl: import ehsctl works in $real_on_path too ($pth, with numpy from $numpy_dir)"
            else
              echo "ehsctl: note: python3 on PATH is $real_on_path, which cannot import ehsctl; use $built_for" >&2
            fi
          fi
        fi
      fi
    fi
    ;;
  off) ;;
  *)
    echo "ehsctl: EHS_PTH=$mode: expected auto, venv, user, system or off" >&2
    exit 2
    ;;
esac

#!/usr/bin/env bash
# Makes `import ehsctl` work in a fresh shell: writes ehsctl.pth, one line naming BUILD_DIR/python
# (where the module is built), into the site-packages of the python3 the module was built for
# (CMake's Python3_EXECUTABLE; as root on Debian, /usr/local/lib/python3.X/dist-packages).
# Python reads .pth files at start-up, so a rebuild needs nothing more. Run by scripts/build.sh.
#   bash python/install_pth.sh BUILD_DIR
# When `python3` on PATH is another interpreter of the same ABI (a virtual environment, say),
# it gets the same line, and a note if it lacks numpy.
set -euo pipefail
build=${1:?usage: install_pth.sh BUILD_DIR}
cache="$build/CMakeCache.txt"
grep -q '^EHS_PYTHON:BOOL=ON$' "$cache" 2>/dev/null || exit 0
module_dir=$(cd "$build/python" && pwd)
built_for=$(sed -n 's/^Python3_EXECUTABLE:[A-Z]*=//p' "$cache")

abi() { "$1" -c 'import sysconfig; print(sysconfig.get_config_var("EXT_SUFFIX"))'; }

# Writes ehsctl.pth for interpreter $1 (lines: the module directory, then any extra
# directories given as $2...) and prints the file; returns 1 when no site directory of it can
# be written.
install_for() {
  local py=$1 dir; shift
  local content
  content=$(printf '%s\n' "$module_dir" "$@")
  for dir in $("$py" -c 'import site; print(site.getsitepackages()[0])') \
             $("$py" -c 'import site; print(site.getusersitepackages() if site.ENABLE_USER_SITE else "")'); do
    if mkdir -p "$dir" 2>/dev/null && [ -w "$dir" ]; then
      if [ "$(cat "$dir/ehsctl.pth" 2>/dev/null)" != "$content" ]; then
        printf '%s\n' "$content" > "$dir/ehsctl.pth"
      fi
      echo "$dir/ehsctl.pth"
      return 0
    fi
  done
  return 1
}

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

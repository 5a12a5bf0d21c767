"""PEP 517 build backend of the ehsctl Python module: setuptools.build_meta, with the module
built by the project's CMake (target ehsctl_python) instead of by setuptools' compiler.

pyproject.toml names it (`build-backend = "build_backend"`, `backend-path = ["python"]`); it
needs only what Debian 12 ships (python3-setuptools >= 61, python3-wheel, cmake and the
project's build dependencies), so with `--no-build-isolation` nothing is downloaded:

    python3 -m venv --system-site-packages .venv
    .venv/bin/pip install --no-build-isolation .            # or: pip wheel ... -w dist/

Which CMake build directory:
  - EHS_BUILD_DIR=DIR (or `--config-settings build-dir=DIR`): that tree. An already configured
    tree (build/release, say) is only built, incrementally; a new one is configured first.
  - otherwise build/release when scripts/build.sh configured it (a Release tree of this source,
    the module on, no sanitizer): pip then rebuilds nothing that tree has;
  - otherwise build/wheel under the source tree (Release, without tests and benchmarks).
A missing wheel or an old setuptools in the interpreter is named before anything is built
(setuptools' own message would be "invalid command 'bdist_wheel'").
CMAKE_BUILD_PARALLEL_LEVEL sets the number of jobs (default: the CPUs). setuptools' own
intermediate files go to DIR/setuptools, not into the source tree.

The wheel holds the extension module `ehsctl` (top level, as CMake names it:
ehsctl.cpython-3XX-<arch>.so), and when python/ehsctl.pyi exists the stub beside it
(ehsctl.pyi) and as the PEP 561 stub-only package ehsctl-stubs/ (for mypy, which reads
stubs of an installed single-file module only from there), with python/py.typed in it when
that exists. The version is project(VERSION ...) of CMakeLists.txt.

There is no sdist (build_sdist fails with a message): the module is built from the whole C++
tree. Editable installs are not supported either; for development use PYTHONPATH=DIR/python or
scripts/build.sh, which writes an ehsctl.pth into an active virtual environment.
"""
import os
import re
import shlex
import shutil
import subprocess
import sys
import sysconfig

import setuptools
from setuptools import build_meta as _build_meta
from setuptools.command.build_ext import build_ext as _build_ext

SOURCE_DIR = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
PYTHON_DIR = os.path.join(SOURCE_DIR, "python")
TARGET = "ehsctl_python"


def _say(message):
    print(f"ehsctl build backend: {message}", file=sys.stderr, flush=True)


def project_version():
    """project(ehsctl VERSION x.y.z ...) of the top-level CMakeLists.txt."""
    with open(os.path.join(SOURCE_DIR, "CMakeLists.txt"), encoding="utf-8") as f:
        text = f.read()
    m = re.search(r"\bproject\s*\(\s*ehsctl\b[^)]*?\bVERSION\s+([0-9][0-9A-Za-z.+-]*)", text)
    if not m:
        raise RuntimeError("cannot find project(ehsctl VERSION ...) in CMakeLists.txt")
    return m.group(1)


def _read_cache(build_dir):
    """CMakeCache.txt of build_dir as {name: value}, or {} when it is not configured."""
    cache = {}
    try:
        with open(os.path.join(build_dir, "CMakeCache.txt"), encoding="utf-8") as f:
            for line in f:
                m = re.match(r"^([A-Za-z0-9_.-]+):[A-Z]+=(.*)$", line.rstrip("\n"))
                if m:
                    cache[m.group(1)] = m.group(2)
    except FileNotFoundError:
        pass
    return cache


def _reusable(build_dir):
    """build_dir is a configured Release tree of this source with the module on and no
    sanitizer: what scripts/build.sh leaves, which pip then builds only incrementally."""
    cache = _read_cache(build_dir)
    if not cache or cache.get("CMAKE_BUILD_TYPE") != "Release" or cache.get("EHS_PYTHON") not in (None, "ON"):
        return False
    home = cache.get("CMAKE_HOME_DIRECTORY") or cache.get("ehsctl_SOURCE_DIR")
    if home and os.path.realpath(home) != os.path.realpath(SOURCE_DIR):
        return False
    flags = " ".join(v for k, v in cache.items() if k.startswith("CMAKE_CXX_FLAGS") or k.endswith("_LINKER_FLAGS"))
    return "-fsanitize=" not in flags


def _build_dir(config_settings):
    settings = config_settings or {}
    given = settings.get("build-dir") or os.environ.get("EHS_BUILD_DIR")
    if given:
        return os.path.abspath(os.path.expanduser(given)), True
    # The tree scripts/build.sh built, when there is one: pip then rebuilds nothing it has.
    release = os.path.join(SOURCE_DIR, "build", "release")
    if _reusable(release):
        return release, True
    return os.path.join(SOURCE_DIR, "build", "wheel"), False


def _check_interpreter():
    """setuptools' build_meta needs setuptools >= 61 and wheel in the interpreter pip runs:
    without wheel it fails with "invalid command 'bdist_wheel'", which names neither."""
    missing = []
    try:
        import wheel  # noqa: F401  (bdist_wheel)
    except ImportError:
        missing.append("wheel")
    version = tuple(int(x) for x in re.findall(r"\d+", setuptools.__version__)[:1] or [0])
    if version < (61,):
        missing.append(f"setuptools >= 61 (it has {setuptools.__version__})")
    if missing:
        raise RuntimeError(
            f"the interpreter building the wheel, {sys.executable}, lacks {' and '.join(missing)}: "
            "on Debian install python3-wheel and python3-setuptools and use /usr/bin/python3 (or a venv made "
            "from it with --system-site-packages), else pip install wheel setuptools into this interpreter; "
            "then pip install --no-build-isolation .")


def _interpreter():
    """The python3 CMake should build for: this one, or its base when this is a virtual
    environment that sees the base's numpy (a stable path, so that the build directory still
    configures after the environment is removed)."""
    base = getattr(sys, "_base_executable", sys.executable)
    if base != sys.executable and os.path.exists(base):
        ok = subprocess.run([base, "-c", "import numpy"], capture_output=True).returncode == 0
        if ok:
            return base
    return sys.executable


def _run(cmd, **kwargs):
    _say("$ " + " ".join(shlex.quote(c) for c in cmd))
    subprocess.run(cmd, check=True, **kwargs)


def cmake_build(config_settings=None):
    """Configures (when needed) and builds the target ehsctl_python; returns the built module."""
    build_dir, given = _build_dir(config_settings)
    cmake = shutil.which("cmake")
    if not cmake:
        raise RuntimeError("cmake not found (Debian: apt-get install cmake; scripts/install-deps.sh)")
    cache = _read_cache(build_dir)
    configured = bool(cache)
    if configured and cache.get("EHS_PYTHON") not in (None, "ON"):
        raise RuntimeError(f"{build_dir} is configured with EHS_PYTHON={cache.get('EHS_PYTHON')}: "
                           "the module is not built there; configure it with -DEHS_PYTHON=ON")
    cached_python = cache.get("Python3_EXECUTABLE", "")
    if not configured or (cached_python and not os.path.exists(cached_python)):
        cmd = [cmake, "-S", SOURCE_DIR, "-B", build_dir, f"-DPython3_EXECUTABLE={_interpreter()}",
               "-DEHS_PYTHON=ON"]
        if not configured:
            cmd += ["-DCMAKE_BUILD_TYPE=Release"]
            if not given:  # our own tree: only what the module needs
                cmd += ["-DEHS_BUILD_TESTS=OFF", "-DEHS_BUILD_BENCH=OFF", "-DEHS_INSTALL=OFF"]
        _run(cmd, stdout=sys.stderr)
        cache = _read_cache(build_dir)
    flags = " ".join(v for k, v in cache.items() if k.startswith("CMAKE_CXX_FLAGS")
                     or k.endswith("_LINKER_FLAGS"))
    if "-fsanitize=" in flags:
        raise RuntimeError(f"{build_dir} is a sanitizer build (-fsanitize in its flags): its module "
                           "imports only with the sanitizer runtime in LD_PRELOAD, so it is not "
                           "packaged; use a Release tree (build/release, or none: build/wheel)")
    jobs = os.environ.get("CMAKE_BUILD_PARALLEL_LEVEL") or str(os.cpu_count() or 1)
    _run([cmake, "--build", build_dir, "--target", TARGET, "-j", jobs], stdout=sys.stderr)

    suffix = sysconfig.get_config_var("EXT_SUFFIX")
    module = os.path.join(build_dir, "python", "ehsctl" + suffix)
    if not os.path.isfile(module):
        found = sorted(f for f in os.listdir(os.path.join(build_dir, "python"))
                       if f.startswith("ehsctl.") and f.endswith(".so"))
        raise RuntimeError(f"{module} was not built (found: {', '.join(found) or 'none'}): {build_dir} "
                           f"builds for {cache.get('Python3_EXECUTABLE')}, not for this "
                           f"interpreter ({sys.executable}); use another EHS_BUILD_DIR")
    return build_dir, module


class CMakeBuildExt(_build_ext):
    """build_ext that takes the module from CMake, and adds the stub when there is one."""

    def build_extension(self, ext):
        build_dir, module = cmake_build(_CONFIG_SETTINGS)
        dest = self.get_ext_fullpath(ext.name)
        os.makedirs(os.path.dirname(dest), exist_ok=True)
        shutil.copyfile(module, dest)
        shutil.copymode(module, dest)
        # The FMU binaries, beside the module, where ehsctl.fmu() looks for them.
        fmu_dest = os.path.join(os.path.dirname(dest), "ehsctl_fmu")
        shutil.rmtree(fmu_dest, ignore_errors=True)
        fmu_src = os.path.join(build_dir, "lib", "ehsctl", "fmu")
        if os.path.isdir(fmu_src):
            os.makedirs(fmu_dest)
            for name in sorted(os.listdir(fmu_src)):
                if name.endswith(".so"):
                    shutil.copyfile(os.path.join(fmu_src, name), os.path.join(fmu_dest, name))
        if not self.inplace:
            # build_lib outlives a build: what an earlier one copied goes first.
            stubs_pkg = os.path.join(self.build_lib, "ehsctl-stubs")
            shutil.rmtree(stubs_pkg, ignore_errors=True)
            if os.path.exists(os.path.join(self.build_lib, "ehsctl.pyi")):
                os.remove(os.path.join(self.build_lib, "ehsctl.pyi"))
            stub = os.path.join(PYTHON_DIR, "ehsctl.pyi")
            if os.path.isfile(stub):
                shutil.copyfile(stub, os.path.join(self.build_lib, "ehsctl.pyi"))
                os.makedirs(stubs_pkg, exist_ok=True)
                shutil.copyfile(stub, os.path.join(stubs_pkg, "__init__.pyi"))
                marker = os.path.join(PYTHON_DIR, "py.typed")
                if os.path.isfile(marker):
                    shutil.copyfile(marker, os.path.join(stubs_pkg, "py.typed"))


_CONFIG_SETTINGS = None


def _setup_kwargs(config_settings):
    build_dir, _ = _build_dir(config_settings)
    scratch = os.path.join(build_dir, "setuptools")
    os.makedirs(scratch, exist_ok=True)
    return dict(
        version=project_version(),
        packages=[],
        py_modules=[],
        ext_modules=[setuptools.Extension("ehsctl", sources=[])],
        cmdclass={"build_ext": CMakeBuildExt},
        options={"build": {"build_base": os.path.join(scratch, "build")},
                 "egg_info": {"egg_base": scratch}},
        zip_safe=False,
    )


class _Backend(_build_meta._BuildMetaBackend):
    def run_setup(self, setup_script="setup.py"):
        os.chdir(SOURCE_DIR)
        setuptools.setup(**_setup_kwargs(_CONFIG_SETTINGS))

    def _with_settings(self, method, *args, config_settings=None, **kwargs):
        global _CONFIG_SETTINGS
        _CONFIG_SETTINGS = config_settings
        return method(*args, config_settings=config_settings, **kwargs)

    def get_requires_for_build_wheel(self, config_settings=None):
        return self._with_settings(super().get_requires_for_build_wheel,
                                   config_settings=config_settings)

    def build_wheel(self, wheel_directory, config_settings=None, metadata_directory=None):
        _check_interpreter()
        build_dir, _ = _build_dir(config_settings)
        _say(f"building the module in {build_dir} (incremental when it is built already); pip shows "
             "the build's own lines with -v")
        return self._with_settings(super().build_wheel, wheel_directory,
                                   config_settings=config_settings,
                                   metadata_directory=metadata_directory)

    def prepare_metadata_for_build_wheel(self, metadata_directory, config_settings=None):
        return self._with_settings(super().prepare_metadata_for_build_wheel, metadata_directory,
                                   config_settings=config_settings)


_BACKEND = _Backend()

get_requires_for_build_wheel = _BACKEND.get_requires_for_build_wheel
prepare_metadata_for_build_wheel = _BACKEND.prepare_metadata_for_build_wheel
build_wheel = _BACKEND.build_wheel


def get_requires_for_build_sdist(config_settings=None):
    return []


def build_sdist(sdist_directory, config_settings=None):
    raise RuntimeError("ehsctl has no sdist: the module is built from the whole C++ tree. Build a "
                       "wheel from a checkout instead: pip wheel --no-build-isolation --no-deps . -w dist/")

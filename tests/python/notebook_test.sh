#!/usr/bin/env bash
# examples/paper.ipynb, run headless as a user would (jupyter-nbconvert --execute), in a
# scratch directory so that its results/ land there: every cell must run (nbconvert stops at
# the first error, and the notebook's own asserts check the tuned and the Python-PID runs), and
# the figures must be in the executed notebook.
#   bash tests/python/notebook_test.sh SOURCE_DIR [sanitized]     (PYTHONPATH: the module)
set -euo pipefail
src=$(cd "${1:?usage: notebook_test.sh SOURCE_DIR [sanitized]}" && pwd)
if [ "${2:-}" = sanitized ]; then
  echo "skipped: a sanitizer build (its module needs the sanitizer runtime preloaded into the kernel)"; exit 77
fi
if ! command -v jupyter-nbconvert >/dev/null || ! python3 -c 'import ipykernel, pandas' 2>/dev/null; then
  echo "skipped: jupyter-nbconvert, ipykernel or pandas missing (Debian: jupyter-nbconvert python3-ipykernel python3-pandas)"
  exit 77
fi
tmp=$(mktemp -d)
trap 'rm -rf "$tmp"' EXIT
cp "$src/examples/paper.ipynb" "$tmp/"
cd "$tmp"
PYDEVD_DISABLE_FILE_VALIDATION=1 timeout 600 jupyter-nbconvert --to notebook --execute paper.ipynb \
  --output executed.ipynb --ExecutePreprocessor.timeout=300
python3 - executed.ipynb <<'PY'
import json, sys
nb = json.load(open(sys.argv[1]))
outputs = [o for c in nb["cells"] if c["cell_type"] == "code" for o in c["outputs"]]
assert not [o for o in outputs if o["output_type"] == "error"], "a cell raised"
images = sum("image/png" in o.get("data", {}) for o in outputs)
assert images == 3, f"expected 3 figures, got {images}"
text = "".join("".join(o["text"]) if isinstance(o.get("text"), list) else o.get("text", "") for o in outputs)
assert "max |y_python - y_builtin| = 0.0e+00 m" in text, text
print(f"notebook: {len(nb['cells'])} cells ran, {images} figures")
PY

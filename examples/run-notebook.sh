#!/bin/sh
# Executes a notebook with Debian's `jupyter nbconvert` (jupyter-nbconvert, on PYTHON's
# nbconvert module) and the python3 kernel (python3-ipykernel's
# kernelspec, /usr/share/jupyter/kernels/python3), offline, then renders the executed notebook
# to HTML. Fails on any cell error (nbconvert exits non-zero) and names what is missing.
# Usage: run-notebook.sh PYTHON NOTEBOOK.ipynb OUTDIR    (ctest: the test python_notebook)
# PYTHONPATH must hold the ehss package; the figures go to OUTDIR (EHSS_NOTEBOOK_OUT).
set -eu
py=$1 nb=$2 out=$3
name=$(basename "$nb" .ipynb)
fail() { echo "run-notebook: $*" >&2; exit 1; }
"$py" -c 'import nbconvert, nbclient' 2>/dev/null ||
  fail "$py cannot import nbconvert/nbclient: install Debian python3-nbconvert (packaging/install-deps.sh)"
command -v jupyter >/dev/null && jupyter nbconvert --version >/dev/null 2>&1 ||
  fail "no 'jupyter nbconvert' command: install Debian jupyter-core and jupyter-nbconvert (packaging/install-deps.sh)"
"$py" -c 'import matplotlib' 2>/dev/null || fail "$py cannot import matplotlib: install Debian python3-matplotlib"
"$py" -c 'from jupyter_client.kernelspec import KernelSpecManager as K; K().get_kernel_spec("python3")' 2>/dev/null ||
  fail "no Jupyter kernelspec 'python3': install Debian python3-ipykernel (it provides /usr/share/jupyter/kernels/python3)"
mkdir -p "$out"
rm -f "$out/$name.ipynb" "$out/$name.html" "$out"/*.png
# PYDEVD_DISABLE_FILE_VALIDATION: quiets ipykernel's debugger warning about frozen modules.
export EHSS_NOTEBOOK_OUT="$out" MPLCONFIGDIR="$out/.matplotlib" PYDEVD_DISABLE_FILE_VALIDATION=1
start=$(date +%s%N)
jupyter nbconvert --to notebook --execute --ExecutePreprocessor.timeout=300 \
  --ExecutePreprocessor.kernel_name=python3 --output-dir "$out" --output "$name" "$nb"
end=$(date +%s%N)
jupyter nbconvert --to html --output-dir "$out" --output "$name" "$out/$name.ipynb"
pngs=$(find "$out" -maxdepth 1 -name '*.png' -size +10k | wc -l)
[ "$pngs" -ge 1 ] || fail "the notebook saved no figure (PNG over 10 kB) in $out"
echo "run-notebook: $nb executed in $(( (end - start) / 1000000 )) ms (kernel start included);" \
  "$pngs figures and $name.html in $out"

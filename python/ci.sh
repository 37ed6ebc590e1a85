#!/usr/bin/env bash
# The Python bindings' check: a virtual environment at VENV_DIR (made, or reused when it is
# there), the test requirements (python/requirements-test.txt), the bindings installed as a
# user installs them (`pip install ./python`, a release build by maturin in the cargo target
# dir), the import, then pytest on python/tests (which builds the release `sea-sim` and
# `sea-impedance-replay` it compares with).
#
#     python/ci.sh VENV_DIR
set -euo pipefail
if [ $# -ne 1 ]; then
    echo "usage: python/ci.sh VENV_DIR" >&2
    exit 2
fi
venv="$1"
cd "$(dirname "$0")/.."
python3 -m venv "$venv"
pip=("$venv/bin/pip" install --disable-pip-version-check --quiet --timeout 60 --retries 5)
"${pip[@]}" --only-binary=:all: -r python/requirements-test.txt
"${pip[@]}" ./python
"$venv/bin/python" -c "import sea_impedance"
"$venv/bin/python" -m pytest -q python/tests

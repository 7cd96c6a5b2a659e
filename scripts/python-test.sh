#!/usr/bin/env bash
# Builds the Python package in a fresh venv (pip install ".[test,fleet]": the sdist's CMake build,
# core and diagnosis modules) and runs its pytest suite. Used by .ci/run; the venv is
# build/python-venv (recreated each time).
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."

scripts/install-deps.sh
venv=build/python-venv
rm -rf "$venv" build/python
python3 -m venv "$venv"
"$venv/bin/python" -m pip install -q --upgrade pip
start=$SECONDS
CMAKE_BUILD_PARALLEL_LEVEL="$(nproc)" "$venv/bin/python" -m pip install -q ".[test,fleet]" \
    --config-settings=cmake.define.SECTAN_PYTHON_DIAGNOSIS=ON
echo "== pip install: $((SECONDS - start)) s"
# Outside the source tree, so `import sectan` is the installed package.
cd build
set +e
"../$venv/bin/python" -m pytest -q -p no:cacheprovider ../python/tests
rc=$?
set -e
if ((rc == 5)); then
    echo "python-test: pytest collected no tests (exit 5): the suite was not found" >&2
    exit 1
fi
exit "$rc"

#!/usr/bin/env bash
# Installs the Debian 12 packages sectan's build, tests, examples and tools use, if any is missing.
# Sourced or run by scripts/test.sh and scripts/demo.sh.
set -euo pipefail

packages=(
    build-essential cmake ninja-build   # toolchain
    libeigen3-dev                       # core (public headers)
    libsundials-dev                     # sectan::cvode
    catch2                              # tests
    libbenchmark-dev                    # bench/
    libceres-dev nlohmann-json3-dev libcli11-dev  # sectan::diagnosis and the tools
    libcsv-dev                          # sectan::diagnosis: the trial CSV reader
    libmuparser-dev                     # sectan::diagnosis: --derive expressions
    gnuplot-nox                         # figures
    chromium                            # browser test of the HTML report
    python3-venv python3-dev            # the Python package (scripts/python-test.sh, pip install .)
)

missing=()
for p in "${packages[@]}"; do
    if ! dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q 'install ok installed'; then
        missing+=("$p")
    fi
done

if ((${#missing[@]})); then
    echo "installing: ${missing[*]}"
    sudo=()
    if [[ $(id -u) -ne 0 ]]; then sudo=(sudo); fi
    "${sudo[@]}" apt-get update
    "${sudo[@]}" env DEBIAN_FRONTEND=noninteractive apt-get install -y "${missing[@]}"
fi

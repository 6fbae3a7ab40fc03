#!/usr/bin/env bash
# Installs the Debian 12 packages mdplab needs, only those that are missing (fast when all are
# present). Uses sudo when not run as root.
set -euo pipefail

packages=(
  g++ cmake ninja-build pkg-config
  libeigen3-dev libsuitesparse-dev libnlopt-cxx-dev coinor-libclp-dev zlib1g-dev
  catch2 libcli11-dev nlohmann-json3-dev libfmt-dev libbenchmark-dev
  doxygen graphviz clang-format
  chromium libxml2-utils  # the report tests: render the HTML headless, check it is well-formed
  chromium-driver python3-selenium  # the walkthrough pages: stepped through in a real browser
  libpetsc-real-dev libopenmpi-dev openmpi-bin  # the distributed backend (--backend petsc)
  pybind11-dev python3-dev python3-numpy python3-scipy  # the Python module (apps/python)
)
# Extra packages for optional parts, requested with MDPLAB_EXTRA_PACKAGES="pkg1 pkg2".
if [[ -n "${MDPLAB_EXTRA_PACKAGES:-}" ]]; then
  read -r -a extra <<<"${MDPLAB_EXTRA_PACKAGES}"
  packages+=("${extra[@]}")
fi

missing=()
for p in "${packages[@]}"; do
  status=$(dpkg-query -W -f='${Status}' "$p" 2>/dev/null || true)
  [[ "$status" == "install ok installed" ]] || missing+=("$p")
done

if [[ ${#missing[@]} -eq 0 ]]; then
  exit 0
fi

echo "mdplab: installing ${missing[*]}" >&2
sudo=()
if [[ $(id -u) -ne 0 ]]; then sudo=(sudo); fi
export DEBIAN_FRONTEND=noninteractive
"${sudo[@]}" apt-get update -q
"${sudo[@]}" apt-get install -y -q --no-install-recommends "${missing[@]}"

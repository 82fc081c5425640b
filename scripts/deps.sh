#!/bin/sh
# deps.sh - install the Debian 12 packages GADPP needs, only those missing.
#
# Idempotent and quiet: when everything is present it prints nothing and
# returns at once (dpkg-query only), so `make test` and `make sim` can call it
# every time. As root it installs; as another user it uses sudo when sudo
# works without a password, else prints the one command to run and fails.
set -eu

# Keep this list the single source of truth for the project's packages.
PKGS="build-essential pkg-config \
liblcm-dev liblcm-bin \
libbox2d-dev libccd-dev libcmocka-dev \
gcc-arm-none-eabi libnewlib-arm-none-eabi binutils-arm-none-eabi qemu-system-arm \
iproute2 util-linux clang llvm libclang-rt-14-dev valgrind iptables libnetfilter-queue-dev python3 \
chromium liblcm-java openjdk-17-jdk-headless libjchart2d-java \
cmake help2man"

missing=""
for p in $PKGS; do
    st=$(dpkg-query -W -f='${Status}' "$p" 2>/dev/null || true)
    case "$st" in
        *"install ok installed"*) ;;
        *) missing="$missing $p" ;;
    esac
done
[ -z "$missing" ] && exit 0

echo "deps: installing:$missing"
cmd="apt-get install -y -qq --no-install-recommends -o DPkg::Lock::Timeout=300$missing"
if [ "$(id -u)" -eq 0 ]; then
    SUDO=""
elif command -v sudo >/dev/null 2>&1 && sudo -n true 2>/dev/null; then
    SUDO="sudo -n"
else
    echo "deps: missing packages; run as root:" >&2
    echo "  apt-get update && $cmd" >&2
    exit 1
fi
export DEBIAN_FRONTEND=noninteractive
$SUDO apt-get update -qq >/dev/null
# shellcheck disable=SC2086
$SUDO env DEBIAN_FRONTEND=noninteractive $cmd >/dev/null
echo "deps: done"

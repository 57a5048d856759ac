#!/usr/bin/env bash
# scripts/setup.sh - shared by run.sh and test.sh: install what is missing
# (Debian 12, as root or with sudo) and build into build/.
set -euo pipefail

FS_PACKAGES=(meson ninja-build pkg-config gcc libc6-dev libncurses-dev
	libsundials-dev libnlopt-dev libgsl-dev libfyaml-dev libcmocka-dev zlib1g-dev
	libjansson-dev libplplot-dev plplot-driver-cairo tmux python3 openmpi-bin libopenmpi-dev)

fs_install_missing() {
	local missing=()
	for p in "${FS_PACKAGES[@]}"; do
		dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" ||
			missing+=("$p")
	done
	[ ${#missing[@]} -eq 0 ] && return 0
	echo "flightstand: installing ${missing[*]}" >&2
	local sudo=""
	[ "$(id -u)" -ne 0 ] && sudo="sudo"
	$sudo apt-get update -qq
	DEBIAN_FRONTEND=noninteractive $sudo apt-get install -y -qq --no-install-recommends \
		"${missing[@]}" >/dev/null
}

# fs_build DIR [meson options...]: configure once, then build.
fs_build() {
	local dir=$1
	shift
	if [ ! -f "$dir/build.ninja" ]; then
		meson setup "$dir" "$@" >/dev/null
	fi
	ninja -C "$dir" >/dev/null
}

#!/usr/bin/env bash
# Builds oneTBB with ThreadSanitizer into build/tbb-tsan/install, for the tsan preset.
#
# Why: Debian's libtbb.so.12 is not instrumented, so TSan cannot see the synchronisation inside it
# (task spawning, stealing, the task tree's reference counts) and reports TBB's own hand-offs of
# ranges and task objects as data races. Built from Debian's own source package of the installed
# version (same code, same patches), instrumented, those reports disappear without suppressing
# anything of TBB's; what TSan still reports is a real race.
#
# Fetches the source with apt-get source into a private package list (the machine's apt
# configuration is not changed). Idempotent: does nothing when the instrumented library of the
# installed version is already there. About 1.5 minutes on 2 cores.
set -euo pipefail
cd "$(dirname "$0")/.."

version=$(dpkg-query -W -f='${Version}' libtbb-dev)
root=$PWD/build/tbb-tsan
stamp=$root/install/VERSION
if [[ -f $stamp && $(cat "$stamp") == "$version" ]]; then
  echo "tools/build-tbb-tsan.sh: instrumented oneTBB $version present in $root/install"
  exit 0
fi

rm -rf "$root"
mkdir -p "$root/apt/lists/partial" "$root/src"
# The deb-src lines of the machine's Debian release (bookworm on Debian 12).
codename=$(. /etc/os-release && echo "$VERSION_CODENAME")
cat > "$root/apt/sources.list" << EOF
deb-src http://deb.debian.org/debian $codename main
deb-src http://deb.debian.org/debian $codename-updates main
deb-src http://deb.debian.org/debian-security $codename-security main
EOF
apt_options=(-o "Dir::Etc::SourceList=$root/apt/sources.list" -o "Dir::Etc::SourceParts=/dev/null"
             -o "Dir::State::Lists=$root/apt/lists" -o "APT::Sandbox::User=root")
apt-get "${apt_options[@]}" update -qq
(cd "$root/src" && apt-get "${apt_options[@]}" source -qq "onetbb=$version" > /dev/null)
source_dir=$(find "$root/src" -mindepth 1 -maxdepth 1 -type d -name 'onetbb-*' | head -n 1)
[[ -n $source_dir ]] || { echo "tools/build-tbb-tsan.sh: no onetbb source unpacked in $root/src" >&2; exit 1; }

# Only libtbb: no tbbmalloc (TBB then allocates with malloc, which TSan intercepts), no tbbbind
# (hwloc), no tests or examples.
cmake -S "$source_dir" -B "$root/build" -DCMAKE_BUILD_TYPE=RelWithDebInfo -DCMAKE_CXX_FLAGS_RELWITHDEBINFO="-O1 -g1" \
  -DTBB_SANITIZE=thread -DTBB_TEST=OFF -DTBB_EXAMPLES=OFF -DTBBMALLOC_BUILD=OFF -DTBB_STRICT=OFF \
  -DTBB_DISABLE_HWLOC_AUTOMATIC_SEARCH=ON -DCMAKE_INSTALL_PREFIX="$root/install" > "$root/configure.log"
cmake --build "$root/build" -j2 > "$root/build.log"
cmake --install "$root/build" > "$root/install.log"
echo "$version" > "$stamp"
echo "tools/build-tbb-tsan.sh: instrumented oneTBB $version installed in $root/install"

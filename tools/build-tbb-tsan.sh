#!/usr/bin/env bash
# Builds oneTBB with ThreadSanitizer into build/tbb-tsan/install, for the tsan preset.
#
# Why: Debian's libtbb.so.12 is not instrumented, so TSan cannot see the synchronisation inside it
# (task spawning, stealing, the task tree's reference counts) and reports TBB's own hand-offs of
# ranges and task objects as data races. Built from Debian's own source package of the installed
# version (same code, same patches), instrumented, those reports disappear without suppressing
# anything of TBB's; what TSan still reports is a real race.
#
# Fetches the source with apt-get source from the machine's own package sources, read into a
# private package list (the machine's apt configuration is not changed). Idempotent: does nothing when the instrumented library of the
# installed version is already there. Measured: 31-44 s on 2 cores, download included.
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
mkdir -p "$root/apt/lists/partial" "$root/apt/sources.list.d" "$root/src"
# The machine's own package sources (whatever mirror or proxy it uses), as source repositories:
# "deb" becomes "deb-src" in sources.list lines and in the Types of deb822 .sources files.
touch "$root/apt/sources.list"
if [[ -f /etc/apt/sources.list ]]; then
  sed -n 's/^[[:space:]]*deb[[:space:]]/deb-src /p' /etc/apt/sources.list > "$root/apt/sources.list"
fi
for f in /etc/apt/sources.list.d/*.sources; do
  [[ -f $f ]] && sed 's/^Types:.*/Types: deb-src/' "$f" > "$root/apt/sources.list.d/$(basename "$f")"
done
for f in /etc/apt/sources.list.d/*.list; do
  [[ -f $f ]] && sed -n 's/^[[:space:]]*deb[[:space:]]/deb-src /p' "$f" > "$root/apt/sources.list.d/$(basename "$f")"
done
apt_options=(-o "Dir::Etc::SourceList=$root/apt/sources.list" -o "Dir::Etc::SourceParts=$root/apt/sources.list.d"
             -o "Dir::State::Lists=$root/apt/lists" -o "APT::Sandbox::User=root")
apt-get "${apt_options[@]}" update -qq
(cd "$root/src" && apt-get "${apt_options[@]}" source -qq "onetbb=$version" > /dev/null)
source_dirs=("$root"/src/onetbb-*/)
source_dir=${source_dirs[0]%/}
[[ -d $source_dir ]] || { echo "tools/build-tbb-tsan.sh: no onetbb source unpacked in $root/src" >&2; exit 1; }

# Only libtbb: no tbbmalloc (TBB then allocates with malloc, which TSan intercepts), no tbbbind
# (hwloc), no tests or examples.
cmake -S "$source_dir" -B "$root/build" -DCMAKE_BUILD_TYPE=RelWithDebInfo -DCMAKE_CXX_FLAGS_RELWITHDEBINFO="-O1 -g1" \
  -DTBB_SANITIZE=thread -DTBB_TEST=OFF -DTBB_EXAMPLES=OFF -DTBBMALLOC_BUILD=OFF -DTBB_STRICT=OFF \
  -DTBB_DISABLE_HWLOC_AUTOMATIC_SEARCH=ON -DCMAKE_INSTALL_PREFIX="$root/install" > "$root/configure.log"
cmake --build "$root/build" -j2 > "$root/build.log"
cmake --install "$root/build" > "$root/install.log"
echo "$version" > "$stamp"
echo "tools/build-tbb-tsan.sh: instrumented oneTBB $version installed in $root/install"

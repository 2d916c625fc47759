#!/bin/sh
# objcache.sh CACHE IDENTITY SRC OBJ COMMAND...: run COMMAND, the compile of SRC into OBJ (with
# -fstack-usage and -fcallgraph-info also OBJ's .su and .ci), unless CACHE holds the files of the
# same compile, which it then copies. The key: a sha256 of IDENTITY (the compiler's, `cc -v`),
# COMMAND without its -I options and with SRC and OBJ as names, SRC and the headers of SRC's folder.
# For C that includes only the headers of its own folder and the C library's (the robot's
# generated C, the plant): what another work folder (another robot file, a trajectory file, an
# installed package) compiles alike. An entry is written into a temporary folder and renamed into
# place, so that builds running side by side never see half of one.
set -e
cache=$1 identity=$2 src=$3 obj=$4
shift 4
key=$({ printf '%s\n' "$identity"
        for arg in "$@"; do
          case $arg in
            -I*) ;;
            "$src") echo SRC ;;
            "$obj") echo OBJ ;;
            *) printf '%s\n' "$arg" ;;
          esac
        done
        cat "$src"
        for header in "$(dirname "$src")"/*.h; do
          if [ -f "$header" ]; then cat "$header"; fi
        done; } | sha256sum | cut -c1-32)
entry=$cache/obj-$key
base=${obj%.o}
if [ -f "$entry/object.o" ]; then
  cp "$entry/object.o" "$obj"
  for ext in su ci; do
    if [ -f "$entry/object.$ext" ]; then cp "$entry/object.$ext" "$base.$ext"; fi
  done
  exit 0
fi
"$@"
mkdir -p "$cache"
tmp=$(mktemp -d "$cache/.obj-XXXXXX")
cp "$obj" "$tmp/object.o"
for ext in su ci; do
  if [ -f "$base.$ext" ]; then cp "$base.$ext" "$tmp/object.$ext"; fi
done
mv -T "$tmp" "$entry" 2>/dev/null || rm -rf "$tmp"

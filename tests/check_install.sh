#!/bin/sh
# The installed package stands alone: install BUILD into a prefix, copy the prefix elsewhere and
# delete the first one, move the build tree out of the way, then (1) the installed binary runs
# the installed discocyte scene and draws its picture, (2) a consumer project finds the package
# (find_package(rbcshape)), builds, links and gives the energy the binary gives, (3) the installed
# Python module imports and evaluates the same energy. Usage: check_install.sh BUILD_DIR
set -eu
src=$(cd "$(dirname "$0")/.." && pwd)
build=$(cd "$1" && pwd)
tmp=$(mktemp -d)
hidden="$build.hidden-by-check-install"
restore() { [ -d "$hidden" ] && mv "$hidden" "$build"; rm -rf "$tmp"; }
trap restore EXIT
cmake --install "$build" --prefix "$tmp/first" > "$tmp/install.log"
cp -a "$tmp/first" "$tmp/moved"
rm -rf "$tmp/first"
mv "$build" "$hidden"
P="$tmp/moved"
scene="$P/share/rbcshape/configs/discocyte.toml"
cd "$tmp"
"$P/bin/rbcshape" --version
"$P/bin/rbcshape" run "$scene" --set mesh.level=3 --out "$tmp/run" --quiet
grep -q '"picture": "shape.png"' "$tmp/run/summary.json" || { echo "no picture from the installed binary"; exit 1; }
[ -s "$tmp/run/shape.png" ] || { echo "shape.png missing"; exit 1; }
cmake -S "$src/tests/consumer" -B "$tmp/consumer" -DCMAKE_PREFIX_PATH="$P" > "$tmp/consumer.log" 2>&1 ||
  { cat "$tmp/consumer.log"; exit 1; }
cmake --build "$tmp/consumer" > "$tmp/consumer_build.log" 2>&1 || { cat "$tmp/consumer_build.log"; exit 1; }
mine=$("$tmp/consumer/consumer" "$scene" mesh.level=3)
echo "$mine"
cli=$("$P/bin/rbcshape" energy "$scene" --set mesh.level=3 --json | /usr/bin/python3 -c 'import json,sys; print("%.12g" % json.load(sys.stdin)["total"])')
echo "$mine" | grep -q "total $cli\$" || { echo "consumer energy differs from the CLI's $cli"; exit 1; }
PYTHONPATH="$P/lib/python3/dist-packages" /usr/bin/python3 -c "
import rbcshape, sys
u = rbcshape.load_scene('$scene', set={'mesh.level': 3}).energy()[0]
assert '%.12g' % u == '$cli', (u, '$cli')
print('installed module', rbcshape.__version__, 'energy', u)
"
if [ -f "$P/lib/rbcshape/rbcshape_mpi.so" ] && command -v mpirun > /dev/null; then
  printf 'scene = "%s"\nplot = false\n[set]\n"mesh.level" = 3\n[grid]\n"moduli.kb" = [40.0, 60.0]\n' "$scene" > "$tmp/mpi.toml"
  mpirun --allow-run-as-root --oversubscribe -n 2 "$P/bin/rbcshape" sweep "$tmp/mpi.toml" --out "$tmp/mpi" --mpi --quiet
  [ "$(grep -c ',converged,gradient,' "$tmp/mpi/results.csv")" -eq 2 ] || { echo "installed sweep --mpi: not 2 converged rows"; exit 1; }
  echo "installed sweep --mpi: 2 cases converged"
fi
echo "installed package: binary, picture, consumer project and Python module work from a moved prefix"

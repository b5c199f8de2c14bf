#!/usr/bin/env bash
# Builds the Debian package from a configured build tree, installs it with apt-get, runs the
# installed programs from their installed paths (not the build tree), validates the launcher
# and the AppStream metainfo, then removes the package and checks nothing is left behind.
# Usage: packaging/check-package.sh BUILD_DIR        (as root, or with sudo available)
set -euo pipefail
build=${1:?usage: check-package.sh BUILD_DIR}
SUDO=""; [ "$(id -u)" -ne 0 ] && SUDO="sudo"
export DEBIAN_FRONTEND=noninteractive
fail() { echo "check-package: FAILED: $*" >&2; exit 1; }

(cd "$build" && cpack -G DEB >/dev/null) || fail "cpack"
deb=$(ls -1t "$build"/ehss-lab_*_amd64.deb | head -1)
[ -f "$deb" ] || fail "no ehss-lab_*_amd64.deb in $build"
echo "check-package: built $(basename "$deb")"
dpkg-deb -c "$deb" > "$build/package-contents.txt"
for f in ./usr/bin/ehss-cli ./usr/bin/ehss-lab ./usr/bin/ehss-virtual-rig \
         ./usr/share/applications/ehss-lab.desktop \
         ./usr/share/metainfo/io.github.ehsslab.ehss_lab.metainfo.xml \
         ./usr/share/icons/hicolor/scalable/apps/ehss-lab.svg \
         ./usr/share/icons/hicolor/256x256/apps/ehss-lab.png \
         ./usr/share/ehss-lab/experiments/harmonic.json \
         ./usr/share/ehss-lab/register-maps/virtual-rig.json \
         ./usr/share/man/man1/ehss-cli.1.gz ./usr/share/man/man1/ehss-lab.1.gz \
         ./usr/share/man/man1/ehss-virtual-rig.1.gz; do
  grep -q " $f\$" "$build/package-contents.txt" || fail "package lacks $f"
done
depends=$(dpkg-deb -f "$deb" Depends)
grep -q libqt6 <<<"$depends" || fail "Depends not computed (no libqt6 in Depends: $depends)"
# The Python package, when the build has it (EHSS_BUILD_PYTHON): in Debian's dist-packages.
pydir=./usr/lib/python3/dist-packages/ehss
python_pkg=false
if [ -f "$build/python/ehss/__init__.py" ]; then
  python_pkg=true
  for f in $pydir/__init__.py $pydir/_ehss.pyi $pydir/py.typed; do
    grep -q " $f\$" "$build/package-contents.txt" || fail "package lacks $f"
  done
  grep -Eq " $pydir/_ehss\.cpython-[0-9]+-[a-z0-9_]+-linux-gnu\.so\$" "$build/package-contents.txt" \
    || fail "package lacks the compiled module $pydir/_ehss.cpython-*.so"
  grep -q "python3-numpy" <<<"$depends" || fail "Depends lacks python3-numpy: $depends"
  grep -Eq "python3 \(>= 3\.[0-9]+\)" <<<"$depends" || fail "Depends lacks the python3 version: $depends"
fi

$SUDO apt-get install -y -q "$(realpath "$deb")" >/dev/null || fail "apt-get install"
trap '$SUDO apt-get remove -y -q ehss-lab >/dev/null 2>&1 || true' EXIT
version=$(dpkg-deb -f "$deb" Version)
for exe in ehss-cli ehss-lab ehss-virtual-rig; do
  out=$(QT_QPA_PLATFORM=offscreen XDG_RUNTIME_DIR=/tmp /usr/bin/$exe --version 2>/dev/null)
  [ "$out" = "$exe $version" ] || fail "$exe --version printed '$out', expected '$exe $version'"
done
echo "check-package: every executable reports version $version"
/usr/bin/ehss-cli run harmonic --json > "$build/installed-run.json" || fail "installed ehss-cli run"
grep -q '"load_sensing"' "$build/installed-run.json" || fail "installed run JSON"
/usr/bin/ehss-cli run /usr/share/ehss-lab/experiments/multistep.json --supply load_sensing >/dev/null \
  || fail "installed experiment file"
if $python_pkg; then
  # Imported from the installed package (run from / so no source or build tree is on sys.path),
  # and its run equals the installed CLI's.
  run_json=$(realpath "$build/installed-run.json")
  py_out=$(cd / && env -u PYTHONPATH PYTHONDONTWRITEBYTECODE=1 /usr/bin/python3 -c '
import json, sys, ehss
assert ehss.__file__.startswith("/usr/lib/python3/dist-packages/ehss/"), ehss.__file__
r = ehss.run("harmonic")
cli = json.load(open(sys.argv[1]))
strip = lambda o: ({k: strip(v) for k, v in o.items() if "wall" not in k} if isinstance(o, dict)
                 else [strip(v) for v in o] if isinstance(o, list) else o)  # (the events carry wall times)
assert strip(r.metrics) == strip(cli), "ehss.run differs from the installed ehss-cli"
assert r.ticks == 15000 and r.signals["vspc"]["p1_Pa"].shape == (15000,)
assert callable(ehss._ehss.merge) and callable(ehss._ehss.fit), "the installed _ehss lacks merge/fit (Study.cpp)"
print(ehss.__file__)' "$run_json") || fail "installed Python package: $py_out"
  echo "check-package: import ehss from $py_out: run equals the installed ehss-cli"
fi
# The Slurm scripts: installed executable, and the submitter answers --help (no cluster needed).
for f in submit-study.sh ehss-sweep.sbatch ehss-merge.sbatch; do
  [ -x "/usr/share/ehss-lab/slurm/$f" ] || fail "/usr/share/ehss-lab/slurm/$f missing or not executable"
done
/usr/share/ehss-lab/slurm/submit-study.sh --help | grep -q -- '--resubmit' || fail "installed submit-study.sh --help"
rt=$(mktemp -d); chmod 700 "$rt"
XDG_RUNTIME_DIR=$rt QT_QPA_PLATFORM=offscreen /usr/bin/ehss-lab --screenshot "$build/installed-screenshot.png" --after 2 \
  || fail "installed ehss-lab --screenshot"
[ -s "$build/installed-screenshot.png" ] || fail "no screenshot written"
# The man pages hold every option (ehss-cli: per command, from each command's --help);
# roff's escaped hyphen (\-) is read as '-'.
# (read whole into a variable: grep -q closing a pipe early would fail it under pipefail)
manpage() { zcat "/usr/share/man/man1/$1.1.gz" | sed 's/\\-/-/g'; }
for exe in ehss-cli ehss-lab ehss-virtual-rig; do
  page=$(manpage $exe)
  grep -q -- '--version' <<<"$page" || fail "man page of $exe lacks --version"
done
page=$(manpage ehss-cli)
grep -q 'COMMAND OPTIONS' <<<"$page" || fail "ehss-cli man page lacks the command options"
for opt in --record --shard --integrator --register-map; do
  grep -q -- "$opt" <<<"$page" || fail "ehss-cli man page lacks $opt"
done
desktop-file-validate /usr/share/applications/ehss-lab.desktop || fail "desktop-file-validate"
# --pedantic: not even a pedantic hint may remain (the validator exits 0 on those otherwise).
as_out=$(appstreamcli validate --no-net --pedantic /usr/share/metainfo/io.github.ehsslab.ehss_lab.metainfo.xml) || fail "appstreamcli validate: $as_out"
echo "$as_out"
grep -q "pedantic" <<<"$as_out" && fail "appstreamcli pedantic issues: $as_out"

$SUDO apt-get remove -y -q ehss-lab >/dev/null || fail "apt-get remove"
trap - EXIT
for p in /usr/bin/ehss-cli /usr/bin/ehss-lab /usr/share/ehss-lab /usr/share/applications/ehss-lab.desktop \
         /usr/lib/python3/dist-packages/ehss; do
  [ ! -e "$p" ] || fail "$p left behind after removal"
done
echo "check-package: ok ($(wc -l < "$build/package-contents.txt") entries)"

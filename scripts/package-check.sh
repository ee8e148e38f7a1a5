#!/usr/bin/env bash
# Builds the Debian package from a built release tree (default build/ci), checks it with lintian
# (no errors), installs it with apt-get (root only; only this .deb, whose dependencies the build
# machine already has), runs the installed binaries on the installed scenes (mca run, mca-studio
# --offscreen under xvfb-run, --version and --help without a display), checks that Depends covers
# every shared library they load (ldd, mapped to packages by dpkg -S: the libraries they link
# directly must be in Depends, every other one in what Depends pulls in), validates the desktop
# entry and the AppStream metainfo, and purges the package at the end. Skips the install part
# (saying so) when not root or when an mca-studio package is installed already.
set -euo pipefail
here=$(cd "$(dirname "$0")/.." && pwd)
build=${1:-$here/build/ci}
work=$(mktemp -d)
installed_by_us=0
cleanup() {
  if [ "$installed_by_us" = 1 ]; then
    DEBIAN_FRONTEND=noninteractive apt-get purge -y -q mca-studio >/dev/null || true
    echo "package: purged"
  fi
  rm -rf "$work"
}
trap cleanup EXIT
fail() { echo "package: FAILED: $*" >&2; exit 1; }

start=$SECONDS
(cd "$build" && cpack -G DEB -B "$work/cpack" >"$work/cpack.log" 2>&1) ||
  { cat "$work/cpack.log" >&2; fail "cpack"; }
deb=$(ls "$work"/cpack/mca-studio_*_amd64.deb)
echo "package: built $(basename "$deb") ($(du -k "$deb" | cut -f1) KiB) in $((SECONDS - start)) s"
depends=$(dpkg-deb -f "$deb" Depends)
echo "package: Depends: $depends"

# lintian: no errors (warnings are listed, not fatal).
lintian --fail-on error --tag-display-limit 0 "$deb" >"$work/lintian.log" 2>&1 ||
  { cat "$work/lintian.log" >&2; fail "lintian reports errors"; }
echo "package: lintian: no errors ($(grep -c '^W:' "$work/lintian.log" || true) warnings," \
     "$(grep -c '^I:' "$work/lintian.log" || true) infos)"
{ grep -v 'root privileges' "$work/lintian.log" || true; } | sed 's/^/package:   /' | head -40

# The files inside, before installing: desktop entry and metainfo validate.
mkdir -p "$work/root"
dpkg-deb -x "$deb" "$work/root"
desktop-file-validate "$work"/root/usr/share/applications/*.desktop || fail "desktop-file-validate"
appstreamcli validate --no-net "$work"/root/usr/share/metainfo/*.metainfo.xml >"$work/as.log" 2>&1 ||
  { cat "$work/as.log" >&2; fail "appstreamcli validate"; }
echo "package: desktop-file-validate and appstreamcli validate: ok ($((SECONDS - start)) s so far)"

if [ "$(id -u)" -ne 0 ]; then
  echo "package: not root: the install, run and purge checks are skipped"
  exit 0
fi
if dpkg-query -W -f='${Status}' mca-studio 2>/dev/null | grep -q "ok installed"; then
  echo "package: an mca-studio package is installed already: the install checks are skipped"
  exit 0
fi
# Never remove anything: apt-get is asked for this .deb alone, and a plan that removes a package
# stops the check before it starts.
plan=$(DEBIAN_FRONTEND=noninteractive apt-get install -s "$deb" 2>&1) || { echo "$plan" >&2; fail "apt-get -s"; }
if echo "$plan" | grep -q '^Remv'; then echo "$plan" >&2; fail "installing would remove packages"; fi
DEBIAN_FRONTEND=noninteractive apt-get install -y -q --no-install-recommends "$deb" >"$work/apt.log" 2>&1 ||
  { cat "$work/apt.log" >&2; fail "apt-get install"; }
installed_by_us=1
echo "package: installed ($((SECONDS - start)) s so far)"

cd "$work"
scene=/usr/share/mca-studio/scenes/penetration.json
[ -f "$scene" ] || fail "$scene not installed"
/usr/bin/mca --version | grep -q "mca 0.1.0" || fail "mca --version"
env -u DISPLAY -u WAYLAND_DISPLAY /usr/bin/mca-studio --version >"$work/v.txt" 2>&1 || { cat "$work/v.txt"; fail "mca-studio --version without a display"; }
grep -q "mca-studio 0.1.0" "$work/v.txt" || { cat "$work/v.txt"; fail "mca-studio --version says"; }
env -u DISPLAY -u WAYLAND_DISPLAY /usr/bin/mca-studio --help >"$work/h.txt" 2>&1 || fail "mca-studio --help without a display"
grep -q -- "--offscreen" "$work/h.txt" || fail "mca-studio --help says"
coarse=(--set solver.automaton_size=2e-3 --set solver.end_time=10e-6 --threads 2)
/usr/bin/mca validate penetration >/dev/null || fail "mca validate penetration (the installed scene by name)"
/usr/bin/mca run "$scene" "${coarse[@]}" --out "$work/run" >"$work/run.log" 2>&1 || { cat "$work/run.log"; fail "mca run"; }
grep -q '"status": "completed"' "$work/run/summary.json" || fail "mca run: no completed summary.json"
xvfb-run -a -s "-screen 0 1280x1024x24" /usr/bin/mca-studio --offscreen "$scene" "${coarse[@]:0:4}" \
  --export-image "$work/p.png" --size 640x360 >"$work/studio.log" 2>&1 || { cat "$work/studio.log"; fail "mca-studio --offscreen"; }
[ "$(head -c 8 "$work/p.png" | od -An -tx1 | tr -d ' ')" = "89504e470d0a1a0a" ] || fail "mca-studio --offscreen wrote no PNG"
man -w mca >/dev/null && man -w mca-studio >/dev/null || fail "man pages"
echo "package: installed mca run, mca validate by name, mca-studio --offscreen, --version, --help: ok" \
     "($((SECONDS - start)) s so far)"

# Depends against ldd. The package of a library: dpkg -S of its path or of its /usr twin (Debian
# 12 is merged-/usr and dpkg knows one of the two), asked once for all of them.
t0=$SECONDS
for bin in /usr/bin/mca /usr/bin/mca-studio; do
  ldd "$bin" | awk -v b="$bin" '$2 == "=>" && $3 ~ /^\// {print b, $1, $3}'
done >"$work/ldd.txt"
awk '{p = $3; print p; if (p ~ /^\/usr\//) print substr(p, 5); else print "/usr" p}' "$work/ldd.txt" |
  sort -u | xargs dpkg -S 2>/dev/null | awk -F': ' '{split($1, a, ":"); print $2, a[1]}' >"$work/owners.txt" || true
pkg_of() {
  awk -v p="$1" -v q="${1#/usr}" -v r="/usr$1" '$1 == p || $1 == q || $1 == r {print $2; exit}' "$work/owners.txt"
}
# Depends' names (alternatives and versions dropped) and what they pull in, recursively.
names() { tr ',|' '\n\n' | sed 's/(.*)//; s/:any//; s/ //g' | sed '/^$/d' | sort -u; }
direct=$(echo "$depends" | names)
closure=$direct
frontier=$direct
while [ -n "$frontier" ]; do
  next=$(dpkg-query -W -f='${Depends},${Pre-Depends}\n' $frontier 2>/dev/null | names |
         comm -23 - <(echo "$closure"))
  closure=$(printf '%s\n%s\n' "$closure" "$next" | sed '/^$/d' | sort -u)
  frontier=$next
done
missing=0
for bin in /usr/bin/mca /usr/bin/mca-studio; do
  needed=$(objdump -p "$bin" | awk '/NEEDED/ {print $2}')
  while read -r b lib path; do
    [ "$b" = "$bin" ] || continue
    pkg=$(pkg_of "$path")
    if [ -z "$pkg" ]; then echo "package: $bin loads $path, which no package owns" >&2; missing=1; continue; fi
    if echo "$needed" | grep -qx "$lib"; then
      echo "$direct" | grep -qx "$pkg" || { echo "package: $bin links $lib ($pkg), not in Depends" >&2; missing=1; }
    else
      echo "$closure" | grep -qx "$pkg" || { echo "package: $bin loads $lib ($pkg), not pulled in by Depends" >&2; missing=1; }
    fi
  done <"$work/ldd.txt"
  echo "package: $bin: $(grep -c "^$bin " "$work/ldd.txt") libraries loaded, $(echo "$needed" | wc -l) linked directly"
done
echo "package: Depends and what it pulls in ($(echo "$closure" | wc -l) packages) cover them" \
     "($((SECONDS - t0)) s)"
[ "$missing" = 0 ] || fail "Depends does not cover what the binaries load"
echo "package: ok in $((SECONDS - start)) s"

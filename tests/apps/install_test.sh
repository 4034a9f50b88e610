#!/bin/sh
# Improv as a user installs it: `cmake --install BUILD --prefix P`, then the installed command
# run from another folder — --version, check and run on the installed examples, and serve,
# whose page and three.js come from P/share/improv/web — plus its man page and completion.
#   install_test.sh BUILD_DIR
set -eu
build=$1
work=$(mktemp -d /tmp/improv-install-XXXXXX)
server=""
trap '[ -n "$server" ] && kill "$server" 2>/dev/null; rm -rf "$work"' EXIT
prefix=$work/prefix
cmake --install "$build" --prefix "$prefix" >/dev/null
cd "$work"
improv=$prefix/bin/improv
"$improv" --version | grep -Eq '^improv [0-9]+\.[0-9]+ \((commit [0-9a-f]+|unknown commit)\)$'
test -s "$prefix/share/man/man1/improv.1"
grep -q 'serve' "$prefix/share/bash-completion/completions/improv"
"$improv" check "$prefix/share/improv/examples/joke.improv" >/dev/null
"$improv" run "$prefix/share/improv/examples/joke.improv" --seconds 1 | grep -q '"event":"script.start"'
# The examples that import files from animation tools find them installed beside them.
"$improv" check "$prefix/share/improv/examples/robot.improv" >/dev/null
"$improv" check "$prefix/share/improv/examples/walk-styles.improv" >/dev/null

# serve, from here, with no source tree to fall back on: its page and three.js are installed.
"$improv" serve "$prefix/share/improv/examples/joke.improv" --port 0 --seconds 20 >serve.txt 2>&1 &
server=$!
url=""
for _ in $(seq 100); do
  url=$(grep -oE 'http://127\.0\.0\.1:[0-9]+/\?token=[0-9a-f]+' serve.txt | head -n 1 || true)
  [ -n "$url" ] && break
  sleep 0.1
done
test -n "$url" || { cat serve.txt; exit 1; }
base=${url%%/\?*}
node -e '
  const [page, base] = process.argv.slice(1);
  const paths = [page, base + "/viewer.js", base + "/node_modules/three/build/three.module.js",
                 base + "/node_modules/three/build/three.core.js",
                 base + "/node_modules/three/examples/jsm/controls/OrbitControls.js",
                 base + "/node_modules/three/examples/jsm/loaders/GLTFLoader.js",
                 base + "/node_modules/three/examples/jsm/utils/SkeletonUtils.js",
                 base + "/node_modules/three/examples/jsm/utils/BufferGeometryUtils.js"];
  Promise.all(paths.map((p) => fetch(p).then((r) => [p, r.status]))).then((all) => {
    const bad = all.filter(([, status]) => status !== 200);
    if (bad.length) { console.error(bad); process.exit(1); }
  }, (e) => { console.error(e); process.exit(1); });
' "$url" "$base"
# And they are the installed files, not the source tree's: one taken away is not found.
rm "$prefix/share/improv/web/steering.js"
node -e 'fetch(process.argv[1]).then((r) => process.exit(r.status === 404 ? 0 : 1), () => process.exit(1))' \
  "$base/steering.js"
kill "$server"
wait "$server" 2>/dev/null || true
server=""
echo "installed improv ran from another folder"

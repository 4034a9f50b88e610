#!/bin/sh
# The C client library as a user gets it: `cmake --install BUILD --prefix P`, then a C99
# program built with pkg-config and one with CMake's find_package(ImprovClient), both run; the
# header compiles as C99 and as C++; the library exports only improv_* symbols.
#   install_test.sh BUILD_DIR SOURCE_DIR
set -eu
build=$1 source=$2
work=$(mktemp -d /tmp/improv-install-XXXXXX)
trap 'rm -rf "$work"' EXIT
prefix=$work/prefix
cmake --install "$build" --prefix "$prefix" >/dev/null
test -f "$prefix/include/improv/client.h"
library=$(find "$prefix" -name 'libimprov-client.so' | head -n 1)
test -n "$library"
pc=$(find "$prefix" -name improv-client.pc | head -n 1)
test -n "$pc"

# Only improv_* is exported.
others=$(nm -D --defined-only "$library" | awk '{print $3}' | grep -v '^improv_' || true)
if [ -n "$others" ]; then echo "exported beyond improv_*: $others"; exit 1; fi

# The header is C99 and C++.
printf '#include <improv/client.h>\nint main(void) { return improv_error(0) == 0; }\n' >"$work/h.c"
cc -std=c99 -Wall -Wextra -pedantic -Werror -fsyntax-only -I"$prefix/include" "$work/h.c"
c++ -std=c++17 -Wall -Wextra -pedantic -Werror -fsyntax-only -x c++ -I"$prefix/include" "$work/h.c"

# pkg-config, from any folder; the program runs and says why it cannot reach a stage.
export PKG_CONFIG_PATH="$(dirname "$pc")"
cd "$work"
cc -std=c99 -Wall -Wextra -pedantic -Werror "$source/clients/c/examples/researcher.c" \
  $(pkg-config --cflags --libs improv-client) -Wl,-rpath,"$(dirname "$library")" -o researcher
if ./researcher nats://127.0.0.1:1 lobby >out.txt 2>&1; then echo "connected to nothing?"; exit 1; fi
grep -q "no NATS server answers at nats://127.0.0.1:1" out.txt || { cat out.txt; exit 1; }

# CMake's find_package.
mkdir -p "$work/cmake-user"
cat >"$work/cmake-user/CMakeLists.txt" <<'CMAKE'
cmake_minimum_required(VERSION 3.16)
project(puppet C)
find_package(ImprovClient REQUIRED)
add_executable(puppeteer puppeteer.c)
target_link_libraries(puppeteer PRIVATE ImprovClient::improv-client)
CMAKE
cp "$source/clients/c/examples/puppeteer.c" "$work/cmake-user/"
cmake -S "$work/cmake-user" -B "$work/cmake-user/build" -DCMAKE_PREFIX_PATH="$prefix" \
  -DCMAKE_BUILD_RPATH="$(dirname "$library")" >/dev/null
cmake --build "$work/cmake-user/build" >/dev/null
if echo 'Otto "Wave"' | "$work/cmake-user/build/puppeteer" nats://127.0.0.1:1 lobby \
  >out.txt 2>&1; then echo "connected to nothing?"; exit 1; fi
grep -q "no NATS server answers" out.txt || { cat out.txt; exit 1; }
# Against a live stage on a real nats-server: the installed researcher (C) and the Python
# module direct actors and hear their selections; a bad directive is refused with its reason.
nats=$(command -v nats-server || echo /usr/sbin/nats-server)
port=$(node -e 'const s=require("net").createServer().listen(0,"127.0.0.1",()=>{console.log(s.address().port);s.close()})')
"$nats" -a 127.0.0.1 -p "$port" -js -sd "$work/store" >"$work/nats.log" 2>&1 &
nats_pid=$!
stage_pid=""
trap 'kill $nats_pid ${stage_pid:-} 2>/dev/null; rm -rf "$work"' EXIT
url=nats://127.0.0.1:$port
for _ in $(seq 100); do grep -q "Server is ready" "$work/nats.log" && break; sleep 0.1; done
"$build/improv" serve "$source/examples/joke.improv" --no-page --seconds 60 --nats "$url" \
  --stage installed >"$work/stage.txt" 2>&1 &
stage_pid=$!
for _ in $(seq 100); do
  ./researcher "$url" installed 'Otto "Wave_left"' 2 >researcher.txt 2>&1 &
  researcher_pid=$!
  sleep 0.3
  if grep -q "no node of stage" researcher.txt; then wait $researcher_pid || true; continue; fi
  wait $researcher_pid || true
  break
done
grep -q '"actor":"Otto","event":"action.select".*"action":"Wave_left"' researcher.txt ||
  { echo "researcher:"; head -20 researcher.txt; exit 1; }
echo 'Otto "Wave_lfet"' | "$work/cmake-user/build/puppeteer" "$url" installed >out.txt 2>&1 || true
grep -q 'did you mean "Wave_left"' out.txt || { cat out.txt; exit 1; }
IMPROV_CLIENT_LIBRARY=$library python3 "$source/clients/python/examples/researcher.py" "$url" \
  installed 'Elli "Wave_right"' 2 >python.txt 2>&1
grep -q "'actor': 'Elli', 'event': 'action.select'.*'action': 'Wave_right'" python.txt ||
  { echo "python:"; head -20 python.txt; exit 1; }
echo "installed, built with pkg-config and with CMake, ran against a live stage, in C and Python"

#!/bin/sh
# The installed library serves outside programs: `meson install` into a temporary folder, then
# the README's library example (examples/readme_example.c, which must equal the README's code
# block) and the C++ example compile with `pkg-config --cflags --libs floqtrack` alone and run a
# shipped study through the runner. Usage: install_test.sh BUILD_DIR SOURCE_DIR
set -u
build=$1
src=$2
. "$src/tests/cli/common.sh"
# the README's snippet is the example
awk '/^## Library/{f=1} f&&/^```c$/{g=1;next} g&&/^```$/{exit} g{print}' "$src/README.md" >"$tmp/readme.c"
if ! cmp -s "$tmp/readme.c" "$src/examples/readme_example.c"; then
    echo "FAIL the README's library example differs from examples/readme_example.c"
    diff "$tmp/readme.c" "$src/examples/readme_example.c"
    fail=1
fi
meson install -C "$build" --destdir "$tmp/root" --quiet >/dev/null 2>&1 || { echo "FAIL meson install"; exit 1; }
pc=$(find "$tmp/root" -name floqtrack.pc | head -n 1)
[ -n "$pc" ] || { echo "FAIL no floqtrack.pc installed"; exit 1; }
prefix=$(sed -n 's/^prefix=//p' "$pc")
mkdir "$tmp/pc"
sed "s|^prefix=.*|prefix=$tmp/root$prefix|" "$pc" >"$tmp/pc/floqtrack.pc"
flags=$(PKG_CONFIG_PATH="$tmp/pc" pkg-config --cflags --libs floqtrack) || { echo "FAIL pkg-config"; exit 1; }
# a library built with the sanitizers needs its runtime first: the programs then use them too
so=$(find "$tmp/root" -name 'libfloqtrack.so.*' -type f | head -n 1)
if ldd "$so" | grep -q libasan; then
    flags="-fsanitize=address,undefined $flags"
fi
libdir=$(PKG_CONFIG_PATH="$tmp/pc" pkg-config --variable=libdir floqtrack)
# the installed tool's folder of the same study: what the examples' ft_batch_run must write
(cd "$src" && LD_LIBRARY_PATH="$libdir" "$tmp/root$prefix/bin/floqtrack" run studies/classic.yaml \
    -o "$tmp/out-cli" --no-plot --quiet) || { echo "FAIL the installed floqtrack run"; fail=1; }
run() { # NAME BINARY: run from the source folder (the example loads studies/classic.yaml) and
        # write the study's folder into $tmp/out-NAME (ft_batch_run): the CLI's tables
    out_dir="$tmp/out-$(echo "$1" | tr -c 'a-zA-Z0-9\n' -)"
    if out=$(cd "$src" && LD_LIBRARY_PATH="$libdir" "$2" "$out_dir" 2>&1) && echo "$out" | grep -q "bands.cut_on_hz = 84.0" \
        && echo "$out" | grep -q ": written$"; then
        echo "ok   $1: $(echo "$out" | head -n 1)"
    else
        echo "FAIL $1: $out"
        fail=1
    fi
    for f in "$tmp"/out-cli/*.csv; do
        cmp -s "$f" "$out_dir/$(basename "$f")" || { echo "FAIL $1: $(basename "$f") differs from the CLI's"; fail=1; }
    done
}
# shellcheck disable=SC2086
if cc -std=c11 -Wall -Wextra -Werror "$src/examples/readme_example.c" $flags -o "$tmp/c_example"; then
    run "C program, installed headers and library" "$tmp/c_example"
else
    echo "FAIL the C example does not compile against the installed library"
    fail=1
fi
if command -v c++ >/dev/null 2>&1 && [ -f "$src/examples/cpp_example.cpp" ]; then
    # shellcheck disable=SC2086
    if c++ -std=c++17 -Wall -Wextra -Werror "$src/examples/cpp_example.cpp" $flags -o "$tmp/cpp_example"; then
        run "C++ program" "$tmp/cpp_example"
    else
        echo "FAIL the C++ example does not compile against the installed headers"
        fail=1
    fi
fi
# the shared library exports the public API only
so=$(find "$tmp/root" -name 'libfloqtrack.so.*' -type f | head -n 1)
other=$(nm -D --defined-only "$so" | awk '{print $3}' | grep -v '^ft_[a-z]' | head -n 5)
if [ -n "$other" ]; then
    echo "FAIL the shared library exports more than the ft_ API: $other"
    fail=1
else
    echo "ok   the shared library exports $(nm -D --defined-only "$so" | grep -c ' ft_') ft_ symbols and nothing else"
fi
# every public header compiles on its own (C), and the umbrella includes every one
inc="$tmp/root$prefix/include"
for h in "$inc"/floqtrack/*.h; do
    name=$(basename "$h")
    printf '#include <floqtrack/%s>\nint main(void) { return 0; }\n' "$name" >"$tmp/h.c"
    cc -std=c11 -Wall -Wextra -Werror -I"$inc" -c "$tmp/h.c" -o "$tmp/h.o" 2>"$tmp/err" \
        || { echo "FAIL floqtrack/$name does not compile alone: $(head -n 3 "$tmp/err")"; fail=1; }
    if command -v c++ >/dev/null 2>&1; then
        cp "$tmp/h.c" "$tmp/h.cpp"
        c++ -std=c++17 -Wall -Wextra -Werror -I"$inc" -c "$tmp/h.cpp" -o "$tmp/h.o" 2>"$tmp/err" \
            || { echo "FAIL floqtrack/$name does not compile alone as C++: $(head -n 3 "$tmp/err")"; fail=1; }
    fi
    [ "$name" = floqtrack.h ] || grep -q "floqtrack/$name" "$inc/floqtrack/floqtrack.h" \
        || { echo "FAIL the umbrella header does not include floqtrack/$name"; fail=1; }
done
[ "$fail" = 0 ] && echo "ok   every installed header compiles alone (C and C++) and is in the umbrella header"
exit $fail

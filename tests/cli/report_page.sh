#!/bin/sh
# report.html in a real browser (Debian's chromium, headless): a single case and a sweep with
# plots; each page must load without console errors, every image must render with a non-zero
# size (each SVG plot inline, and each plot of the folder on the page), every link must point to
# a file that exists, and a sweep's page must link every case's page. Skipped (exit 77) only
# where chromium is not installed (tools/setup installs it).
# Usage: report_page.sh FLOQTRACK SOURCE_DIR
set -u
exe=$1
src=$2
browser=$(command -v chromium || command -v chromium-browser || true)
if [ -z "$browser" ]; then
    echo "SKIP: chromium is not installed (tools/setup installs the Debian package chromium)"
    exit 77
fi
. "$src/tests/cli/common.sh"
need_gnuplot "the pages would have no plots to check"
"$exe" run "$src/studies/classic.yaml" -o "$tmp/classic" --quiet || { echo "FAIL classic run"; fail=1; }
"$exe" run "$src/studies/sweep-pads.yaml" -o "$tmp/sweep" --quiet --jobs 2 || { echo "FAIL sweep run"; fail=1; }

# One page in the browser: console messages on stderr, the page's images and links (written by
# the probe page below into its own DOM, which --dump-dom prints).
check_page() { # folder holding report.html
    dir=$1
    name=$(echo "$dir" | sed "s|$tmp/||")
    probe="$tmp/probe-$(echo "$name" | tr '/' '_').html"
    cat >"$probe" <<HTML
<!DOCTYPE html><html><body><iframe id="f" src="file://$dir/report.html" width="1300" height="900"></iframe>
<pre id="out">not loaded</pre>
<script>
window.addEventListener('load', function () {
  var d = document.getElementById('f').contentDocument, out = [''];
  var imgs = d.images;
  out.push('images ' + imgs.length);
  for (var i = 0; i < imgs.length; i++) {
    var r = imgs[i].getBoundingClientRect();
    var ok = imgs[i].complete && imgs[i].naturalWidth > 0 && imgs[i].naturalHeight > 0 && r.width > 0 && r.height > 0;
    out.push((ok ? 'image-ok ' : 'image-bad ') + imgs[i].alt);
  }
  var links = d.querySelectorAll('a[href]');
  for (var j = 0; j < links.length; j++) out.push('link ' + links[j].getAttribute('href'));
  out.push('title ' + d.title);
  document.getElementById('out').textContent = out.join('\n');
});
</script></body></html>
HTML
    profile=$(mktemp -d "$tmp/profile.XXXXXX")
    timeout 120 "$browser" --headless --no-sandbox --disable-gpu --disable-background-networking \
        --disable-component-update --disable-sync --no-first-run --user-data-dir="$profile" \
        --allow-file-access-from-files --enable-logging=stderr --v=0 --virtual-time-budget=10000 \
        --dump-dom "file://$probe" >"$probe.dom" 2>"$probe.log"
    if ! grep -q '^images ' "$probe.dom"; then
        echo "FAIL $name: the page did not load in chromium"; sed -n 1,20p "$probe.log"; fail=1; return
    fi
    if grep -E 'CONSOLE|Uncaught|Failed to load|net::ERR' "$probe.log" | grep -q .; then
        echo "FAIL $name: the browser reported errors:"; grep -E 'CONSOLE|Uncaught|Failed to load|net::ERR' "$probe.log"; fail=1
    fi
    n_img=$(grep -c '^image-ok ' "$probe.dom")
    if grep -q '^image-bad ' "$probe.dom"; then
        echo "FAIL $name: images not rendered: $(grep '^image-bad ' "$probe.dom" | tr '\n' ' ')"; fail=1
    fi
    n_svg=$(ls "$dir" | grep -c '\.svg$')
    if [ "$n_img" -ne "$n_svg" ] || [ "$n_svg" -eq 0 ]; then
        echo "FAIL $name: $n_img images rendered for $n_svg plots in the folder"; fail=1
    fi
    for f in "$dir"/*.svg; do
        grep -q "^image-ok $(basename "$f")\$" "$probe.dom" || { echo "FAIL $name: $(basename "$f") not on the page"; fail=1; }
    done
    grep '^link ' "$probe.dom" | cut -c6- | sed 's/&amp;/\&/g' | while read -r link; do
        case "$link" in
        '#'*) id=${link#\#}; grep -q "id=\"$id\"" "$dir/report.html" || echo "FAIL $name: anchor $link missing" ;;
        *://*|//*) echo "FAIL $name: a link leaves the folder: $link" ;;
        *) [ -e "$dir/$link" ] || echo "FAIL $name: link to a missing file: $link" ;;
        esac
    done >"$probe.links"
    if [ -s "$probe.links" ]; then cat "$probe.links"; fail=1; fi
    # nothing is fetched: no script, style sheet, font or image from elsewhere
    if grep -Eq '(src|href)="(https?:)?//' "$dir/report.html" || grep -q '<script' "$dir/report.html"; then
        echo "FAIL $name: the page is not self-contained"; fail=1
    fi
    echo "ok   $name: loaded, $n_img images rendered, $(grep -c '^link ' "$probe.dom") links checked"
}

check_page "$tmp/classic"
check_page "$tmp/sweep"
check_page "$tmp/sweep/case-005"
# the sweep's page is an index of every case, each linked to the case's own page
for i in 1 2 3 4 5 6 7 8 9; do
    grep -q "href=\"case-00$i/report.html\"" "$tmp/sweep/report.html" || { echo "FAIL sweep: case $i not linked"; fail=1; }
done
# run.json lists every file of the folder (report.html and plots included) with its SHA-256
for f in $(cd "$tmp/classic" && ls | grep -v '^run.json$'); do
    h=$(sha256sum "$tmp/classic/$f" | cut -c1-64)
    grep -q "\"sha256\":\"$h\"" "$tmp/classic/run.json" || { echo "FAIL run.json: $f not listed with its SHA-256"; fail=1; }
done
[ $fail = 0 ] && echo "report_page: all ok"
exit $fail

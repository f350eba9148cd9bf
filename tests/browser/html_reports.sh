#!/usr/bin/env bash
# report.html of reproduce, compare and campaign rendered in headless Chromium (docs/reports.md).
#   html_reports.sh UVTRACK_CLI SOURCE_DIR OUT_DIR
# For each report type: generate the report with the CLI, render report.html once (--dump-dom for
# the DOM and --screenshot for OUT_DIR/screenshots/<type>.png, kept), and check
#   - the DOM has one <figure class="plot"> with an inline <svg> per SVG file the command drew, and
#     (campaign --no-plots) none and the "Figures are off" note;
#   - the verdict cells: td.pass / td.fail, as many as the report's data says;
#   - no network request: the HTML has no src= attribute, no <link>, no <script>, no // URL outside
#     a plain <a href="http(s)://...">, and Chromium's NetLog records no request made by the page;
#   - no console message at all (the page has no script; any message is an error such as a
#     Content-Security-Policy violation or a parse problem).
# A control page with a deliberate console message and a remote image first shows that both
# detections work with this Chromium. Missing Chromium is a failure: run `make deps`.
set -uo pipefail
CLI=$1
SRC=$2
OUT=$3
failures=0
fail() { echo "FAIL: $*" >&2; failures=$((failures + 1)); }

CHROMIUM=""
for c in chromium chromium-browser; do
  if command -v "$c" > /dev/null 2>&1; then CHROMIUM=$c; break; fi
done
if [ -z "$CHROMIUM" ]; then
  echo "FAIL: Chromium is not installed (no chromium on PATH); run \`make deps\` (scripts/install_deps.sh installs Debian's chromium)" >&2
  exit 1
fi

rm -rf "$OUT"
mkdir -p "$OUT/screenshots" "$OUT/browser"

# Headless Chromium with a throw-away profile and the browser's own background traffic off.
# NetLog: every request the network stack sees; the page's own are those whose network isolation
# key is the file:// page's (Chromium's update/account traffic has none).
render() {  # render NAME URL [SCREENSHOT] -> $OUT/browser/NAME.{dom,err,netlog.json}, the screenshot
  local name=$1 url=$2 shot=${3:-$OUT/screenshots/$1.png}
  timeout 120 "$CHROMIUM" --headless --no-sandbox --disable-gpu --user-data-dir="$OUT/browser/profile-$name" \
    --no-first-run --disable-background-networking --disable-component-update --disable-sync --disable-default-apps \
    --disable-extensions --enable-logging=stderr --v=0 --window-size=1280,2000 \
    --log-net-log="$OUT/browser/$name.netlog.json" --screenshot="$shot" --dump-dom "$url" \
    > "$OUT/browser/$name.dom" 2> "$OUT/browser/$name.err"
  local rc=$?
  rm -rf "$OUT/browser/profile-$name"
  return $rc
}
console_lines() { grep -E ':CONSOLE(\(|:|\])' "$1" || true; }
page_requests() { grep '"network_isolation_key":"file://' "$1" | grep -o '"url":"[^"]*"' || true; }
count() { grep -o -- "$1" "$2" | wc -l; }

# ---- control: the detections see a console message and a page request ----
cat > "$OUT/browser/control.html" <<'EOF'
<!DOCTYPE html><html><head><meta charset="utf-8"><title>control</title></head><body>
<img src="http://example.invalid/control.png" alt=""><script>console.error("control message")</script></body></html>
EOF
if ! render control "file://$OUT/browser/control.html" "$OUT/browser/control.png"; then
  fail "chromium could not render the control page (see $OUT/browser/control.err)"
fi
[ -n "$(console_lines "$OUT/browser/control.err")" ] || fail "control: the console message was not seen in Chromium's log"
page_requests "$OUT/browser/control.netlog.json" | grep -q example.invalid || fail "control: the page request was not seen in the NetLog"

# ---- one report ----
# check_report NAME DIR FIGURE_DIR EXPECTED_PASS EXPECTED_FAIL [noplots]
check_report() {
  local name=$1 dir=$2 figdir=$3 want_pass=$4 want_fail=$5 noplots=${6:-}
  local html="$dir/report.html"
  if [ ! -s "$html" ]; then fail "$name: no $html"; return; fi
  local svgs=0
  if [ -d "$dir/$figdir" ]; then svgs=$(find "$dir/$figdir" -name '*.svg' | wc -l); fi
  # Static checks of the file.
  grep -q -i 'src=' "$html" && fail "$name: report.html has a src= attribute: $(grep -o -i '.\{30\}src=.\{40\}' "$html" | head -3)"
  grep -q -i '<link\|<script\|<iframe\|<object\|<embed\|@import' "$html" && fail "$name: report.html links or runs something"
  local remote
  remote=$(grep -o -i -E "[a-z:]*href=[\"'][a-z]*:?//[^\"']*" "$html" | grep -v -E '^href="https?://' || true)
  [ -n "$remote" ] && fail "$name: references that are not plain http(s) links: $(echo "$remote" | head -3)"
  # The browser.
  if ! render "$name" "file://$html"; then fail "$name: chromium failed (see $OUT/browser/$name.err)"; return; fi
  [ -s "$OUT/screenshots/$name.png" ] || fail "$name: no screenshot"
  local dom="$OUT/browser/$name.dom"
  local msgs reqs
  msgs=$(console_lines "$OUT/browser/$name.err")
  [ -n "$msgs" ] && fail "$name: console messages: $msgs"
  reqs=$(page_requests "$OUT/browser/$name.netlog.json")
  [ -n "$reqs" ] && fail "$name: the page made network requests: $reqs"
  grep -q '</html>' "$dom" || fail "$name: the DOM dump is incomplete"
  local figures svg_in_dom
  figures=$(count '<figure class="plot"' "$dom")
  svg_in_dom=$(count '<svg' "$dom")
  if [ -n "$noplots" ]; then
    [ "$figures" -eq 0 ] && [ "$svg_in_dom" -eq 0 ] || fail "$name: --no-plots page has $figures figures"
    grep -q 'Figures are off (--no-plots)' "$dom" || fail "$name: the --no-plots page does not say so"
  else
    [ "$svgs" -gt 0 ] || fail "$name: the command drew no SVG figure into $dir/$figdir (gnuplot missing? run \`make deps\`)"
    [ "$figures" -eq "$svgs" ] || fail "$name: $figures inlined figures in the DOM, $svgs SVG files in $figdir/"
    [ "$svg_in_dom" -eq "$svgs" ] || fail "$name: $svg_in_dom <svg> elements in the DOM, $svgs SVG files"
  fi
  local pass fail_cells
  pass=$(count '<td class="pass"' "$dom")
  fail_cells=$(count '<td class="fail"' "$dom")
  [ "$pass" -eq "$want_pass" ] || fail "$name: $pass td.pass cells, expected $want_pass"
  [ "$fail_cells" -eq "$want_fail" ] || fail "$name: $fail_cells td.fail cells, expected $want_fail"
  echo "$name: $figures figures, $pass pass / $fail_cells fail cells, screenshot $OUT/screenshots/$name.png"
}

run_cli() {  # run_cli NAME ARGS...: the command's output in $OUT/NAME.log
  local name=$1
  shift
  local t0=$SECONDS
  if ! "$CLI" "$@" > "$OUT/$name.log" 2>&1; then
    fail "$name: uvtrack $* failed: $(tail -5 "$OUT/$name.log")"
    return 1
  fi
  echo "$name: uvtrack $* ($((SECONDS - t0)) s)"
}

# reproduce: the checks table (and any readings table) colour every verdict cell; report.json says
# how many checks pass and fail.
# adaptive-backstepping: the quickest study that draws figures (about 13 s on two shared cores;
# remus100-manoeuvres and remus100-faults are quicker but draw none).
STUDY=${UVTRACK_HTML_TEST_STUDY:-adaptive-backstepping}
if run_cli reproduce reproduce "$STUDY" --out "$OUT/reproduce" -q; then
  md="$OUT/reproduce/report.md"
  # Verdict cells of report.md's tables: a cell whose last word is pass / **FAIL**.
  cells_pass=$(grep '^|' "$md" | grep -o -E '[| ]pass \|' | wc -l)
  cells_fail=$(grep '^|' "$md" | grep -o -E '[| ]\*\*FAIL\*\* \|' | wc -l)
  checks_pass=$(grep -o '"passed": [0-9][0-9]*' "$OUT/reproduce/report.json" | tail -1 | grep -o '[0-9]*$')
  checks_all=$(grep -o '"checks": [0-9][0-9]*' "$OUT/reproduce/report.json" | tail -1 | grep -o '[0-9]*$')
  [ "$cells_pass" -ge "$checks_pass" ] && [ "$cells_fail" -ge "$((checks_all - checks_pass))" ] ||
    fail "reproduce: report.md has $cells_pass/$cells_fail verdict cells for $checks_pass of $checks_all passing checks"
  check_report reproduce "$OUT/reproduce" figures "$cells_pass" "$cells_fail"
  grep -q "<h2 id=\"checks-$checks_pass-of-$checks_all-pass\"" "$OUT/browser/reproduce.dom" ||
    fail "reproduce: no checks heading ($checks_pass of $checks_all pass)"
fi

# compare: the status row, one verdict cell per controller.
if run_cli compare compare "$SRC/scenarios/default.yaml" --out "$OUT/compare" -q; then
  runs=$(grep -c '"controller":' "$OUT/compare/metrics.json")
  reached=$(grep -c '"status": "reached_end"' "$OUT/compare/metrics.json")
  check_report compare "$OUT/compare" plots "$reached" "$((runs - reached))"
fi
# campaign: the failure-rate column of every report-metric table, one cell per group.
if run_cli campaign campaign "$SRC/campaigns/quick_robustness.yaml" --out "$OUT/campaign" -q; then
  groups=$(grep -c '"grid_index":' "$OUT/campaign/summary.json")
  tables=$(grep -c '^|-' "$OUT/campaign/summary.md")
  failed_groups=$(grep -c '"failures": [1-9]' "$OUT/campaign/summary.json")
  check_report campaign "$OUT/campaign" plots "$(((groups - failed_groups) * tables))" "$((failed_groups * tables))"
  # --no-plots: the same campaign's page without figures, and saying so.
  if run_cli campaign_no_plots campaign "$SRC/campaigns/quick_robustness.yaml" --out "$OUT/campaign_no_plots" -q --no-plots; then
    check_report campaign_no_plots "$OUT/campaign_no_plots" plots "$(((groups - failed_groups) * tables))" \
      "$((failed_groups * tables))" noplots
  fi
  # campaign-report re-renders the same page from the database.
  cp "$OUT/campaign/report.html" "$OUT/browser/campaign_first.html"
  rm "$OUT/campaign/report.html"
  if run_cli campaign_report campaign-report "$OUT/campaign"; then
    cmp -s "$OUT/campaign/report.html" "$OUT/browser/campaign_first.html" ||
      fail "campaign-report wrote another report.html than campaign"
  fi
fi

if [ "$failures" -gt 0 ]; then
  echo "$failures check(s) failed; pages and Chromium logs in $OUT" >&2
  exit 1
fi
echo "all report.html checks pass; screenshots in $OUT/screenshots"

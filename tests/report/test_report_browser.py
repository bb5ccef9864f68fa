"""The report of a tiny campaign, opened in a real browser (Debian's headless Chromium).

Input: tests/report/tiny_campaign/, the OUT/ files of `shearperm reproduce tests/pipeline/tiny.toml`
(two strains, 0.2 mm voxels; images, jobs and snapshots left out): a fixed regression input, not a
reference. Checks:
- `shearperm report` makes index.html and every figure it links; every figure of the report package
  (report/shearperm_report/figures, ALL) is linked, and no "not run" note is on the page;
- the headline table has a row per results.json headline entry, its "this run" and "paper" cells equal
  to the entry's value and paper (4 significant digits), and its verdict the entry's within;
- every number in the tables is finite (or the dash of a value the paper does not give);
- in Chromium, every <img> has loaded (naturalWidth > 0) and the console shows no message of any level
  (Chromium logs console.log/warn/error as INFO:CONSOLE lines);
- a screenshot of the page is written (report_screenshot.png in the working folder) for the reader
  of the test log.
Exit 77 (ctest: skipped) when Chromium is not installed (scripts/install-deps.sh installs it).
Run by ctest with the shearperm binary as argument."""
import html
import html.parser
import json
import os
import re
import shutil
import subprocess
import sys
import tempfile

binary = sys.argv[1]
here = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.path.join(here, "..", "..", "report"))
try:
    from shearperm_report import figures  # the package's figure list (needs Debian's python3-matplotlib)
except ImportError as e:
    print(f"the report package does not import ({e}): python3-matplotlib / python3-numpy missing, test skipped")
    sys.exit(77)
chromium = shutil.which("chromium") or "/usr/bin/chromium"
failures = []

work = tempfile.mkdtemp(prefix="shearperm-report-")
out = os.path.join(work, "OUT")
shutil.copytree(os.path.join(here, "tiny_campaign"), out)
res = subprocess.run([binary, "report", out, "--quiet"], capture_output=True, text=True, timeout=300)
if res.returncode != 0:
    print(f"shearperm report failed ({res.returncode}): {res.stderr}")
    sys.exit(1)
index = json.loads(res.stdout)["report"]
page = open(index).read()
images = re.findall(r'<img[^>]+src="([^"]+)"', page)
missing = [i for i in images if not os.path.exists(os.path.join(os.path.dirname(index), i))]
expected = [m.FILE for m in figures.ALL]
if sorted(images) != sorted(expected) or missing:
    failures.append(f"{len(images)} figures linked of the package's {len(expected)}: absent {sorted(set(expected) - set(images))}, "
                    f"files missing {missing}")
not_run = re.findall(r'<p class="notrun">(.*?)</p>', page, re.S)
if not_run or "not run" in html.unescape(re.sub(r"<[^>]+>", " ", page)):
    failures.append(f"'not run' on the complete fixture: {not_run or 'in the text'}")


class Tables(html.parser.HTMLParser):
    """Every <table> of the page as rows of cell texts (th and td)."""

    def __init__(self):
        super().__init__()
        self.tables, self.cell = [], None

    def handle_starttag(self, tag, attrs):
        if tag == "table":
            self.tables.append([])
        elif tag == "tr" and self.tables:
            self.tables[-1].append([])
        elif tag in ("td", "th"):
            self.cell = ""

    def handle_endtag(self, tag):
        if tag in ("td", "th") and self.cell is not None:
            self.tables[-1][-1].append(self.cell.strip())
            self.cell = None

    def handle_data(self, data):
        if self.cell is not None:
            self.cell += data


def close(text, value):
    """A table cell against a results.json number: '–' for null, else within the 4 digits shown."""
    if value is None:
        return text == "–"
    try:
        return abs(float(text) - value) <= 5e-4 * abs(value) + 1e-300
    except ValueError:
        return False


parser = Tables()
parser.feed(page)
headline = next((t for t in parser.tables if t and t[0][:4] == ["quantity", "what", "this run", "paper"]), None)
results = json.load(open(os.path.join(out, "results.json")))
if headline is None:
    failures.append("no headline table in the page")
else:
    rows = {r[0]: r for r in headline[1:]}
    for h in results["headline"]:
        r = rows.get(h["name"])
        verdict = {True: "within", False: "outside", None: "–"}[h.get("within")]
        if r is None:
            failures.append(f"headline {h['name']} is not in the table")
        elif not close(r[2], h.get("value")) or not close(r[3], h.get("paper")) or r[5] != verdict:
            failures.append(f"headline {h['name']}: the table reads this run {r[2]}, paper {r[3]}, {r[5]}; results.json "
                            f"{h.get('value')}, {h.get('paper')}, {verdict}")
    if len(rows) != len(results["headline"]):
        failures.append(f"the headline table has {len(rows)} rows for {len(results['headline'])} entries")
for cell in (c for t in parser.tables for r in t for c in r):
    if re.fullmatch(r"\s*(nan|inf|-inf|NaN|Infinity)\s*", cell):
        failures.append(f"a table cell reads {cell!r}")

if not os.path.exists(chromium):
    print("Chromium is not installed (scripts/install-deps.sh installs Debian's chromium): browser check skipped")
    sys.exit(77)

# a wrapper page loads the report in a frame and writes what it finds into its own DOM, which
# --dump-dom prints once the page (and every image) has loaded
wrapper = os.path.join(os.path.dirname(index), "browser_check.html")
with open(wrapper, "w") as f:
    f.write("""<!doctype html><html><body><iframe id="r" src="index.html" style="width:1200px;height:900px"></iframe>
<pre id="result">pending</pre><script>
document.getElementById('r').onload = function () {
  var imgs = this.contentDocument.images, bad = [];
  for (var i = 0; i < imgs.length; ++i) if (!imgs[i].complete || imgs[i].naturalWidth === 0) bad.push(imgs[i].getAttribute('src'));
  document.getElementById('result').textContent = 'RESULT ' + JSON.stringify({images: imgs.length, broken: bad});
};
</script></body></html>""")
flags = ["--headless", "--no-sandbox", "--disable-gpu", "--allow-file-access-from-files", "--virtual-time-budget=20000"]
dom = subprocess.run([chromium, *flags, "--enable-logging=stderr", "--v=0", "--dump-dom", "file://" + wrapper], capture_output=True, text=True, timeout=180)
found = re.search(r"RESULT (\{.*?\})", dom.stdout)
if not found:
    failures.append(f"the browser gave no result (exit {dom.returncode}): {dom.stderr[-500:]}")
else:
    r = json.loads(html.unescape(found.group(1)))
    if r["images"] != len(images) or r["broken"]:
        failures.append(f"in the browser: {r['images']} images, not loaded: {r['broken']}")

# console errors of the report itself, and the screenshot
screenshot = os.path.join(os.getcwd(), "report_screenshot.png")
shot = subprocess.run([chromium, *flags, "--enable-logging=stderr", "--v=0", "--window-size=1280,4000", f"--screenshot={screenshot}", "file://" + index],
                      capture_output=True, text=True, timeout=180)
# every console message of the page, whatever its level: Chromium logs them as "INFO:CONSOLE(line)" (or
# ":CONSOLE" with another level) lines, uncaught errors and failed loads too
console = [line for line in shot.stderr.splitlines() + dom.stderr.splitlines()
           if re.search(r":CONSOLE[(:]|Uncaught|Failed to load", line) and "browser_check.html" not in line]
if console:
    failures.append(f"{len(console)} console message(s): " + " | ".join(console[:5]))
if not os.path.exists(screenshot) or os.path.getsize(screenshot) < 10000:
    failures.append(f"no screenshot (exit {shot.returncode})")
else:
    print(f"screenshot of the report: {screenshot}")

shutil.rmtree(work, ignore_errors=True)
if failures:
    print("\n".join(failures))
    sys.exit(1)
print(f"report in the browser: {len(images)} figures loaded, headline table as results.json, no console message")

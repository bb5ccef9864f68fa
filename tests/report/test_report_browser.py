"""The report of a tiny campaign, opened in a real browser (Debian's headless Chromium).

Input: tests/report/tiny_campaign/, the OUT/ files of `shearperm reproduce tests/pipeline/tiny.toml`
(two strains, 0.2 mm voxels; images, jobs and snapshots left out): a fixed regression input, not a
reference. Checks:
- `shearperm report` makes index.html and every figure it links;
- every number in the headline table is finite (or the dash of a value the paper does not give);
- in Chromium, every <img> has loaded (naturalWidth > 0) and the console shows no error;
- a screenshot of the page is written (report_screenshot.png in the working folder) for the reader
  of the test log.
Exit 77 (ctest: skipped) when Chromium is not installed (scripts/install-deps.sh installs it).
Run by ctest with the shearperm binary as argument."""
import html
import json
import os
import re
import shutil
import subprocess
import sys
import tempfile

binary = sys.argv[1]
here = os.path.dirname(os.path.abspath(__file__))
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
if len(images) < 8 or missing:
    failures.append(f"{len(images)} figures linked, missing {missing}")

# the headline table: rows of the results.json names, each value a finite number or a dash
results = json.load(open(os.path.join(out, "results.json")))
for h in results["headline"]:
    if h["value"] is not None and h["name"] not in html.unescape(page) and h.get("what", h["name"]) not in html.unescape(page):
        failures.append(f"headline {h['name']} is not in the page")
for cell in re.findall(r"<td[^>]*>([^<]*)</td>", page):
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
dom = subprocess.run([chromium, *flags, "--dump-dom", "file://" + wrapper], capture_output=True, text=True, timeout=180)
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
console = [line for line in shot.stderr.splitlines() if "CONSOLE" in line]
errors = [line for line in console if ":ERROR:" in line or "Uncaught" in line or "Failed to load" in line]
if errors:
    failures.append("console errors: " + " | ".join(errors[:5]))
if not os.path.exists(screenshot) or os.path.getsize(screenshot) < 10000:
    failures.append(f"no screenshot (exit {shot.returncode})")
else:
    print(f"screenshot of the report: {screenshot}")

shutil.rmtree(work, ignore_errors=True)
if failures:
    print("\n".join(failures))
    sys.exit(1)
print(f"report in the browser: {len(images)} figures loaded, no console error")

#!/usr/bin/python3
"""The report of `concord reproduce`, checked in a real browser.

Runs a short reproduce (one scenario per chapter and a 100-robot swarm, every
horizon cut to a few seconds), then opens every page it wrote in headless
Chromium through chromedriver (Debian's chromium, chromium-driver and
python3-selenium; scripts/setup installs them) from file:// and checks

  * every page loads with no console error and no missing file (images,
    scripts, links to files of the results folder);
  * every figure renders with a non-zero size;
  * every scenario page opens with its verdicts, before the figures, and keeps
    the raw metrics in a closed <details>;
  * the swarm animation's frame advances when it plays, and the scrub bar
    moves it;
  * a time-series figure can be zoomed (drag), read (cursor) and reset
    (double-click);

and keeps a screenshot of each chapter page (OUT/screenshots/) for review.

Usage: report_pages.py --concord BUILD/concord --out DIR
Exit status 0 when every check passes, 1 otherwise (each failure printed).
"""

import argparse
import json
import os
import shutil
import subprocess
import sys
import time
import urllib.parse

SCENARIOS = ["thesis_ch2", "thesis_ch3", "thesis_ch4", "thesis_ch5_case1", "thesis_ch6", "ch6_swap_n100"]
HORIZON_S = 2


def fail(failures, page, message):
    failures.append(f"{page}: {message}")
    print(f"FAIL {page}: {message}", flush=True)


def make_driver():
    try:
        from selenium import webdriver
        from selenium.webdriver.chrome.service import Service
    except ImportError as e:
        sys.exit(f"python3-selenium is missing ({e}); scripts/setup installs it")
    for tool in ("/usr/bin/chromium", "/usr/bin/chromedriver"):
        if not os.path.exists(tool):
            sys.exit(f"{tool} is missing; scripts/setup installs chromium and chromium-driver")
    options = webdriver.ChromeOptions()
    options.binary_location = "/usr/bin/chromium"
    for a in ("--headless", "--disable-gpu", "--window-size=1280,1000", "--allow-file-access-from-files"):
        options.add_argument(a)
    if os.geteuid() == 0:
        options.add_argument("--no-sandbox")  # Chromium refuses to run as root with its sandbox
    options.set_capability("goog:loggingPrefs", {"browser": "ALL"})
    return webdriver.Chrome(service=Service("/usr/bin/chromedriver"), options=options)


def local_targets(driver):
    """Every file the page refers to: images, scripts, links (relative ones)."""
    return driver.execute_script(
        """
        const out = [];
        for (const e of document.querySelectorAll('img[src]')) out.push(['img', e.src]);
        for (const e of document.querySelectorAll('script[src]')) out.push(['script', e.src]);
        for (const e of document.querySelectorAll('a[href]')) out.push(['a', e.href]);
        return out;""")


def file_path(url):
    parsed = urllib.parse.urlparse(url)
    if parsed.scheme != "file":
        return None
    return urllib.parse.unquote(parsed.path)


def check_page(driver, url, failures, name):
    driver.get(url)
    # Images below the fold: bring each into view so that it loads.
    driver.execute_script("for (const i of document.images) i.scrollIntoView(); window.scrollTo(0, 0);")
    deadline = time.time() + 30
    while time.time() < deadline:
        if driver.execute_script("return Array.from(document.images).every(i => i.complete);"):
            break
        time.sleep(0.1)
    for entry in driver.get_log("browser"):
        if entry.get("level") == "SEVERE":
            fail(failures, name, "console error: " + entry.get("message", ""))
    for kind, target in local_targets(driver):
        path = file_path(target)
        if path is None:
            continue
        if not os.path.exists(path):
            fail(failures, name, f"missing file: {kind} {path}")
    sizes = driver.execute_script(
        """
        return Array.from(document.images).map(i => {
          const r = i.getBoundingClientRect();
          return [i.getAttribute('src'), i.naturalWidth, i.naturalHeight, r.width, r.height];
        });""")
    for src, nw, nh, w, h in sizes:
        if not (nw > 0 and nh > 0 and w > 0 and h > 0):
            fail(failures, name, f"figure {src} renders with size {w}x{h} (natural {nw}x{nh})")
    return len(sizes)


def check_scenario_layout(driver, failures, name):
    order = driver.execute_script(
        """
        const ids = Array.from(document.querySelectorAll('h2')).map(h => h.id);
        const raw = document.querySelector('details#raw');
        return [ids, raw !== null && !raw.open];""")
    ids, raw_closed = order
    if not ids or ids[0] != "verdicts":
        fail(failures, name, f"the page does not open with the verdicts (sections {ids})")
    if "figures" in ids and ids.index("figures") < ids.index("verdicts"):
        fail(failures, name, "figures before the verdicts")
    if not raw_closed:
        fail(failures, name, "the raw metrics are not in a closed <details>")


def check_animation(driver, failures, name):
    hosts = driver.execute_script("return document.querySelectorAll('.concord-swarm').length;")
    if hosts == 0:
        fail(failures, name, "no swarm animation")
        return
    state = driver.execute_script(
        """
        const h = document.querySelector('.concord-swarm');
        const c = h.querySelector('canvas');
        return [h.getAttribute('data-frame'), c ? c.width : 0, c ? c.height : 0,
                h.querySelector('input[type=range]') ? Number(h.querySelector('input[type=range]').max) : -1];""")
    frame0, width, height, last = state
    if frame0 != "0" or width <= 0 or height <= 0 or last < 1:
        fail(failures, name, f"animation not ready: frame {frame0}, canvas {width}x{height}, last frame {last}")
        return
    driver.execute_script("document.querySelector('.concord-swarm button').click();")
    time.sleep(0.6)
    playing = driver.execute_script("return document.querySelector('.concord-swarm').getAttribute('data-frame');")
    if int(playing) <= 0:
        fail(failures, name, f"the frame did not advance while playing (frame {playing})")
    driver.execute_script("document.querySelector('.concord-swarm button').click();")  # pause
    paused = driver.execute_script("return document.querySelector('.concord-swarm').getAttribute('data-frame');")
    time.sleep(0.3)
    still = driver.execute_script("return document.querySelector('.concord-swarm').getAttribute('data-frame');")
    if still != paused:
        fail(failures, name, f"the frame moved while paused ({paused} -> {still})")
    target = max(1, last // 2)
    driver.execute_script(
        "const r = document.querySelector('.concord-swarm input[type=range]');"
        f"r.value = {target}; r.dispatchEvent(new Event('input'));")
    scrubbed = driver.execute_script("return document.querySelector('.concord-swarm').getAttribute('data-frame');")
    if int(scrubbed) != target:
        fail(failures, name, f"the scrub bar set frame {scrubbed}, not {target}")


def check_explorer(driver, failures, name):
    from selenium.webdriver.common.action_chains import ActionChains
    from selenium.webdriver.common.by import By
    buttons = driver.find_elements(By.CSS_SELECTOR, "figure[data-plot] button.explore")
    if not buttons:
        fail(failures, name, "no figure can be zoomed")
        return
    figure = buttons[0].find_element(By.XPATH, "./..")
    driver.execute_script("arguments[0].scrollIntoView();", buttons[0])
    buttons[0].click()
    canvases = figure.find_elements(By.TAG_NAME, "canvas")
    if not canvases:
        fail(failures, name, "the explorer drew no canvas")
        return
    canvas = canvases[0]
    full = figure.get_attribute("data-x-range")
    lo, hi = (float(v) for v in full.split(","))
    width = canvas.size["width"]
    # Drag from 30 % to 60 % of the plot area (x offsets from the canvas centre).
    ActionChains(driver).move_to_element_with_offset(canvas, int(-0.2 * width), 0).click_and_hold() \
        .move_by_offset(int(0.3 * width), 0).release().perform()
    zoomed = figure.get_attribute("data-x-range")
    a, b = (float(v) for v in zoomed.split(","))
    if not (lo < a < b < hi and (b - a) < 0.6 * (hi - lo)):
        fail(failures, name, f"dragging did not zoom in: {full} -> {zoomed}")
    ActionChains(driver).move_to_element_with_offset(canvas, 0, 0).perform()
    readout = figure.find_element(By.CSS_SELECTOR, ".readout").text
    if " = " not in readout or "nearest" not in readout:
        fail(failures, name, f"no cursor readout ({readout!r})")
    ActionChains(driver).double_click(canvas).perform()
    if figure.get_attribute("data-x-range") != full:
        fail(failures, name, f"double-click did not zoom out ({figure.get_attribute('data-x-range')} vs {full})")


def screenshot(driver, path):
    height = driver.execute_script("return document.documentElement.scrollHeight;")
    driver.set_window_size(1280, min(max(height, 600), 6000))
    driver.save_screenshot(path)
    driver.set_window_size(1280, 1000)


def main():
    parser = argparse.ArgumentParser()
    parser.add_argument("--concord", required=True)
    parser.add_argument("--out", required=True)
    args = parser.parse_args()
    out = os.path.abspath(args.out)
    report = os.path.join(out, "report")
    shots = os.path.join(out, "screenshots")
    shutil.rmtree(out, ignore_errors=True)
    os.makedirs(shots)

    t0 = time.time()
    run = subprocess.run([args.concord, "reproduce", "--only", ",".join(SCENARIOS), "--set",
                          f"time.horizon_s={HORIZON_S}", "--out", report, "--json"],
                         capture_output=True, text=True)
    print(f"reproduce: exit {run.returncode} in {time.time() - t0:.1f} s", flush=True)
    if run.returncode not in (0, 1):
        sys.exit(f"concord reproduce failed: {run.stderr}")
    summary = json.loads(run.stdout)
    names = [s["name"] for s in summary["scenarios"] if "name" in s]
    if sorted(names) != sorted(SCENARIOS):
        sys.exit(f"reproduce ran {names}, expected {SCENARIOS}")

    failures = []
    driver = make_driver()
    try:
        pages = [("index", os.path.join(report, "index.html"))]
        for s in summary["scenarios"]:
            pages.append((s["name"], os.path.join(report, s["name"], "index.html")))
            sim = os.path.join(report, s["name"], "simulation", "index.html")
            if os.path.exists(sim):
                pages.append((s["name"] + "/simulation", sim))
        figures = 0
        for name, path in pages:
            if not os.path.exists(path):
                fail(failures, name, f"page missing: {path}")
                continue
            figures += check_page(driver, "file://" + path, failures, name)
            if name != "index" and not name.endswith("/simulation"):
                check_scenario_layout(driver, failures, name)
                if name.startswith("thesis_") or name.startswith("ch6_"):
                    screenshot(driver, os.path.join(shots, name + ".png"))
            if name.startswith("thesis_ch6") or name.startswith("ch6_"):
                check_animation(driver, failures, name)
            if name == "thesis_ch4":
                check_explorer(driver, failures, name)
        # The top page links every scenario's page and shows its verdict.
        driver.get("file://" + os.path.join(report, "index.html"))
        links = driver.execute_script(
            "return Array.from(document.querySelectorAll('table.scenarios a')).map(a => a.getAttribute('href'));")
        for s in SCENARIOS:
            if s + "/index.html" not in links:
                fail(failures, "index", f"no link to {s}/index.html")
        verdicts = driver.execute_script(
            "return Array.from(document.querySelectorAll('table.scenarios .verdict')).map(v => v.textContent);")
        if len(verdicts) != len(SCENARIOS):
            fail(failures, "index", f"{len(verdicts)} verdicts for {len(SCENARIOS)} scenarios")
        screenshot(driver, os.path.join(shots, "index.png"))
        print(f"{len(pages)} pages, {figures} figures checked; screenshots in {shots}", flush=True)
    finally:
        driver.quit()
    print(f"total {time.time() - t0:.1f} s", flush=True)
    if failures:
        print(f"{len(failures)} failures", flush=True)
        return 1
    print("all browser checks passed", flush=True)
    return 0


if __name__ == "__main__":
    sys.exit(main())

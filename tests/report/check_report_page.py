#!/usr/bin/env python3
"""Loads an HTML page in headless Chromium (Debian's chromium) and checks it as a reader's
browser would: no console errors, no uncaught exceptions, no failed loads, and every <img>
decoded (naturalWidth > 0). Chromium is driven over the DevTools protocol on a pipe
(--remote-debugging-pipe), so the page itself is loaded unchanged and nothing listens on a port.

usage:
  check_report_page.py --chromium BIN PAGE.html [--screenshot OUT.png] [--min-images N]
  check_report_page.py --chromium BIN --self-test WORK_DIR
      loads a deliberately broken page and passes only if every defect is caught
  check_report_page.py --chromium BIN --report DSSDEM FIXTURE_WRITER LAB_FILE WORK_DIR
      writes synthetic runs, runs `dssdem report` on them and checks the page it wrote
"""
import argparse
import base64
import json
import os
import shutil
import subprocess
import sys
import tempfile
import threading
import time
import queue

TIMEOUT_S = 60.0


class Browser:
    """One headless Chromium with a DevTools session on fds 3 (commands) and 4 (replies)."""

    def __init__(self, chromium, user_data_dir):
        cmd_r, self.cmd_w = os.pipe()
        self.resp_r, resp_w = os.pipe()

        def child_fds():
            # Move the pipe ends above 4 first, so that the dup2 onto 3 and 4 cannot clobber them.
            import fcntl
            a = fcntl.fcntl(cmd_r, fcntl.F_DUPFD, 10)
            b = fcntl.fcntl(resp_w, fcntl.F_DUPFD, 10)
            os.dup2(a, 3)
            os.dup2(b, 4)

        args = [chromium, "--headless", "--no-sandbox", "--disable-gpu",
                "--disable-background-networking", "--disable-component-update", "--disable-sync",
                "--no-first-run", "--no-default-browser-check", "--disable-extensions",
                "--mute-audio", "--hide-scrollbars",
                f"--user-data-dir={user_data_dir}", "--remote-debugging-pipe", "about:blank"]
        self.proc = subprocess.Popen(args, stdin=subprocess.DEVNULL, stdout=subprocess.DEVNULL,
                                     stderr=subprocess.PIPE, preexec_fn=child_fds, close_fds=False)
        os.close(cmd_r)
        os.close(resp_w)
        self.next_id = 0
        self.messages = queue.Queue()
        self.events = []
        threading.Thread(target=self._reader, daemon=True).start()
        threading.Thread(target=self._drain_stderr, daemon=True).start()

    def _drain_stderr(self):
        self.stderr = self.proc.stderr.read()

    def _reader(self):
        buf = b""
        while True:
            chunk = os.read(self.resp_r, 1 << 16)
            if not chunk:
                self.messages.put(None)
                return
            buf += chunk
            while b"\0" in buf:
                msg, buf = buf.split(b"\0", 1)
                self.messages.put(json.loads(msg))

    def call(self, method, params=None, session=None):
        self.next_id += 1
        msg = {"id": self.next_id, "method": method, "params": params or {}}
        if session:
            msg["sessionId"] = session
        os.write(self.cmd_w, json.dumps(msg).encode() + b"\0")
        deadline = time.monotonic() + TIMEOUT_S
        while True:
            m = self._next(deadline, method)
            if m.get("id") == self.next_id:
                if "error" in m:
                    raise RuntimeError(f"{method}: {m['error']}")
                return m.get("result", {})
            self.events.append(m)

    def wait_event(self, name, session, deadline):
        for k, e in enumerate(self.events):
            if e.get("method") == name and e.get("sessionId") == session:
                return self.events.pop(k)
        while True:
            m = self._next(deadline, name)
            if m.get("method") == name and m.get("sessionId") == session:
                return m
            self.events.append(m)

    def _next(self, deadline, what):
        try:
            m = self.messages.get(timeout=max(0.01, deadline - time.monotonic()))
        except queue.Empty:
            raise RuntimeError(f"timed out after {TIMEOUT_S:.0f} s waiting for {what}")
        if m is None:
            raise RuntimeError(f"chromium closed the DevTools pipe while waiting for {what}")
        return m

    def close(self):
        try:
            self.call("Browser.close")
        except Exception:
            pass
        try:
            self.proc.wait(timeout=10)
        except subprocess.TimeoutExpired:
            self.proc.kill()
            self.proc.wait()


IMAGE_PROBE = """JSON.stringify(Array.from(document.images).map(function (img) {
  return {src: img.currentSrc.slice(0, 48), complete: img.complete,
          width: img.naturalWidth, height: img.naturalHeight};
}))"""


def check_page(chromium, page, screenshot=None, screenshot_height=None):
    """Returns (problems, images) for the page at the path `page`."""
    problems = []
    profile = tempfile.mkdtemp(prefix="dssdem-chromium-")
    browser = Browser(chromium, profile)
    try:
        target = browser.call("Target.createTarget", {"url": "about:blank"})["targetId"]
        session = browser.call("Target.attachToTarget", {"targetId": target, "flatten": True})["sessionId"]
        for domain in ("Runtime.enable", "Log.enable", "Page.enable", "Network.enable"):
            browser.call(domain, session=session)
        url = "file://" + os.path.abspath(page)
        nav = browser.call("Page.navigate", {"url": url}, session=session)
        if nav.get("errorText"):
            problems.append(f"navigation failed: {nav['errorText']}")
        browser.wait_event("Page.loadEventFired", session, time.monotonic() + TIMEOUT_S)
        images = json.loads(browser.call("Runtime.evaluate", {"expression": IMAGE_PROBE, "returnByValue": True},
                                         session=session)["result"]["value"])
        if screenshot:
            metrics = browser.call("Page.getLayoutMetrics", session=session)
            size = metrics.get("cssContentSize") or metrics["contentSize"]
            height = int(min(size["height"], screenshot_height or 16000))
            browser.call("Emulation.setDeviceMetricsOverride",
                         {"width": 1200, "height": height, "deviceScaleFactor": 1, "mobile": False},
                         session=session)
            shot = browser.call("Page.captureScreenshot", {"format": "png"}, session=session)
            with open(screenshot, "wb") as f:
                f.write(base64.b64decode(shot["data"]))
        # Everything the page logged up to now: console errors, exceptions, failed loads.
        for e in browser.events:
            if e.get("sessionId") != session:
                continue
            method, params = e.get("method"), e.get("params", {})
            if method == "Runtime.consoleAPICalled" and params.get("type") in ("error", "assert"):
                text = " ".join(str(a.get("value", a.get("description", ""))) for a in params.get("args", []))
                problems.append(f"console.{params['type']}: {text}")
            elif method == "Runtime.exceptionThrown":
                d = params.get("exceptionDetails", {})
                problems.append(f"uncaught exception: {d.get('exception', {}).get('description', d.get('text'))}")
            elif method == "Log.entryAdded" and params.get("entry", {}).get("level") == "error":
                entry = params["entry"]
                problems.append(f"console error ({entry.get('source')}): {entry.get('text')} {entry.get('url', '')}")
            elif method == "Network.loadingFailed":
                problems.append(f"load failed: {params.get('errorText')}")
        for k, img in enumerate(images):
            if not img["complete"] or img["width"] <= 0 or img["height"] <= 0:
                problems.append(f"image {k} did not render ({img['src']}...): "
                                f"naturalWidth {img['width']}, complete {img['complete']}")
    finally:
        browser.close()
        shutil.rmtree(profile, ignore_errors=True)
    return problems, images


def self_test(chromium, work):
    """The checker must catch each kind of defect, or its passes mean nothing."""
    os.makedirs(work, exist_ok=True)
    page = os.path.join(work, "broken.html")
    good_png = ("iVBORw0KGgoAAAANSUhEUgAAAAEAAAABCAYAAAAfFcSJAAAADUlEQVR42mP8z8BQDwAEhQGAhKmMIQAAAABJRU5ErkJggg==")
    with open(page, "w") as f:
        f.write("<!DOCTYPE html><html><head><meta charset='utf-8'><link rel='icon' href='data:,'></head><body>"
                f"<img src='data:image/png;base64,{good_png}'>"
                "<img src='data:image/png;base64,bm90IGEgcG5n'>"
                "<img src='missing-figure.png'>"
                "<script>console.error('planted error');</script>"
                "<script>undefined_function();</script></body></html>")
    problems, images = check_page(chromium, page)
    text = "\n".join(problems)
    wanted = {"the planted console.error": "planted error",
              "the uncaught exception": "undefined_function",
              "the undecodable data URI": "image 1 did not render",
              "the missing image file": "image 2 did not render"}
    missed = [name for name, needle in wanted.items() if needle not in text]
    ok_image = len(images) == 3 and images[0]["width"] == 1
    if missed or not ok_image:
        print("self-test FAILED: the checker missed " + ", ".join(missed or ["the good 1x1 image"]))
        print(text)
        return 1
    print(f"self-test: the checker caught all {len(wanted)} planted defects and passed the good image")
    return 0


def report_test(chromium, dssdem, fixture_writer, lab_file, work):
    shutil.rmtree(work, ignore_errors=True)
    os.makedirs(work)
    subprocess.run([fixture_writer, work], check=True)
    out = os.path.join(work, "report")
    subprocess.run([dssdem, "report", os.path.join(work, "run100"), os.path.join(work, "run200"),
                    "--lab", os.path.join(work, "lab_synthetic.csv"), "--lab", lab_file, "--out", out],
                   check=True)
    page = os.path.join(out, "report.html")
    # 4 curve figures, and per run 2 force-chain snapshots and a rose.
    return check_and_print(chromium, page, os.path.join(work, "report-screenshot.png"), 4 + 2 * 3)


def check_and_print(chromium, page, screenshot, min_images, screenshot_height=None):
    problems, images = check_page(chromium, page, screenshot, screenshot_height)
    if len(images) < min_images:
        problems.append(f"{len(images)} images on the page, expected at least {min_images}")
    if problems:
        print(f"{page}: {len(problems)} problem(s):")
        for p in problems:
            print("  " + p)
        return 1
    print(f"{page}: loads with no console error; all {len(images)} images render "
          f"({', '.join(str(i['width']) + 'x' + str(i['height']) for i in images)})")
    return 0


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--chromium", required=True)
    ap.add_argument("--self-test", metavar="WORK_DIR")
    ap.add_argument("--report", nargs=4, metavar=("DSSDEM", "FIXTURE_WRITER", "LAB_FILE", "WORK_DIR"))
    ap.add_argument("--screenshot")
    ap.add_argument("--screenshot-height", type=int, help="CSS pixels from the top (default: the whole page)")
    ap.add_argument("--min-images", type=int, default=1)
    ap.add_argument("page", nargs="?")
    a = ap.parse_args()
    if a.self_test:
        return self_test(a.chromium, a.self_test)
    if a.report:
        return report_test(a.chromium, *a.report)
    if not a.page:
        ap.error("give PAGE.html, --self-test or --report")
    return check_and_print(a.chromium, a.page, a.screenshot, a.min_images, a.screenshot_height)


if __name__ == "__main__":
    sys.exit(main())

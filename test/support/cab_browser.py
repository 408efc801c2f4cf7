# Copyright 2026 railload_ros developers
# SPDX-License-Identifier: Apache-2.0
"""Headless Chromium (Debian's ``chromium``) on a page, driven over the DevTools protocol
on a loopback websocket (websocket-client): load a URL, evaluate JavaScript, take a
screenshot.  :func:`shown` reads what the cab display shows, from its visible text.
"""

from __future__ import annotations

import base64
import json
import re
import shutil
import subprocess
import time
import urllib.request
from pathlib import Path

#: The cab page's visible figures, read as the operator sees them.
SHOWN = """JSON.stringify({
  freshness: document.body.dataset.freshness,
  alarm: document.getElementById("alarm").textContent,
  detail: document.getElementById("alarm-detail").textContent,
  permit: document.getElementById("permit").textContent,
  stamp: document.body.dataset.stamp,
  wheels: Object.fromEntries(["A", "B", "C", "D"].map(
    (w) => [w, document.querySelector("#wheel-" + w + " .q").textContent])),
  payload: document.getElementById("payload").textContent,
  payload_stamp: document.body.dataset.payloadStamp,
  utilisation: document.getElementById("utilisation").textContent})"""


def chromium_path() -> str | None:
    """The chromium executable, None if it is not installed."""
    return shutil.which("chromium") or shutil.which("chromium-browser")


class Browser:
    """One headless Chromium with one page (close it: :meth:`close`)."""

    def __init__(self, profile: Path, *, width: int = 1280, height: int = 800):
        import websocket

        self.process = subprocess.Popen(
            [chromium_path(), "--headless=new", "--no-sandbox", "--disable-gpu",
             "--no-first-run", "--remote-debugging-address=127.0.0.1",
             "--remote-debugging-port=0", f"--user-data-dir={profile}",
             f"--window-size={width},{height}", "about:blank"],
            stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL, start_new_session=True)
        port_file = profile / "DevToolsActivePort"
        deadline = time.monotonic() + 60.0
        while not port_file.is_file() or not port_file.read_text().strip():
            if time.monotonic() > deadline or self.process.poll() is not None:
                self.close()
                raise RuntimeError("chromium did not open its DevTools port")
            time.sleep(0.05)
        port = int(port_file.read_text().split()[0])
        with urllib.request.urlopen(f"http://127.0.0.1:{port}/json/list", timeout=10) as r:
            page = next(t for t in json.load(r) if t["type"] == "page")
        self.socket = websocket.create_connection(page["webSocketDebuggerUrl"], timeout=30)
        self._id = 0

    def call(self, method: str, **params) -> dict:
        """One DevTools command; its result (events in between are skipped)."""
        self._id += 1
        self.socket.send(json.dumps({"id": self._id, "method": method, "params": params}))
        while True:
            answer = json.loads(self.socket.recv())
            if answer.get("id") == self._id:
                if "error" in answer:
                    raise RuntimeError(f"{method}: {answer['error']}")
                return answer["result"]

    def open(self, url: str) -> None:
        """Load ``url``."""
        self.call("Page.navigate", url=url)

    def evaluate(self, expression: str):
        """The value of a JavaScript expression in the page."""
        result = self.call("Runtime.evaluate", expression=expression, returnByValue=True)
        return result["result"].get("value")

    def screenshot(self, path: Path) -> None:
        """The page as a PNG."""
        data = self.call("Page.captureScreenshot", format="png")["data"]
        Path(path).write_bytes(base64.b64decode(data))

    def close(self) -> None:
        """End the browser."""
        socket = getattr(self, "socket", None)
        if socket is not None:
            socket.close()
        if self.process.poll() is None:
            self.process.kill()
        self.process.wait(timeout=10)


def shown(browser: Browser) -> dict:
    """What the cab page shows now (:data:`SHOWN`), with the wheel loads in N and the
    payload in kg parsed from their text (None where it shows a dash)."""
    view = json.loads(browser.evaluate(SHOWN))
    view["q"] = {wheel: _number(text, "kN", 1e3) for wheel, text in view["wheels"].items()}
    view["payload_kg"] = _number(view["payload"], "kg", 1.0)
    return view


def _number(text: str, unit: str, scale: float) -> float | None:
    match = re.fullmatch(rf"\s*(-?[0-9.]+) {unit}\s*", text)
    return float(match.group(1)) * scale if match else None

"""What the replay tests share: Debian's Chromium through Playwright (the ``browser`` fixture skips,
saying why, where either is missing; `.ci/setup-browser` installs both), a page open in it, and
the page's data decoded as its script does."""

from __future__ import annotations

import base64
import gzip
import math
from pathlib import Path

import numpy as np
import pytest

CHROMIUM = Path("/usr/bin/chromium")
CHROMIUM_ARGS = [
    "--headless", "--no-sandbox", "--disable-gpu", "--disable-background-networking",
    "--disable-component-update", "--disable-sync", "--no-first-run",
]

def decode_page(page: dict) -> dict[str, np.ndarray]:
    """What the page's script does, in numpy: the frames from the packed blob."""
    blob = base64.b64decode(page["blob"])
    if page["compression"] == "gzip":
        blob = gzip.decompress(blob)
    frames, vehicles = page["frames"], page["vehicles"]
    sizes = {"u8": 1, "u16": 2, "u32": 4}
    dtypes = {"u8": "u1", "u16": "<u2", "u32": "<u4"}
    parts, offset = {}, 0
    for s in page["layout"]:
        n = sizes[s["type"]] * s["count"]
        parts[s["name"]] = np.frombuffer(blob, dtype=dtypes[s["type"]], count=s["count"], offset=offset)
        offset += n
    assert offset == len(blob)
    t = np.cumsum(parts["t"].astype(np.uint64)) % 2**32

    def series(name, modulus):
        d = parts[name].astype(np.int64).reshape(vehicles, frames)
        return (np.cumsum(d, axis=1) % modulus).T

    q = page["quantum_m"]
    return {
        "t": t,
        "x": page["origin_x_m"] + series("x", 2**16) * q,
        "y": page["origin_y_m"] + series("y", 2**16) * q,
        "heading": series("heading", 2**8) * (2 * math.pi / 256),
        "mode": parts["mode"].reshape(vehicles, frames).T,
    }



@pytest.fixture(scope="module")
def browser():
    try:
        from playwright import sync_api
    except ImportError as err:
        pytest.skip(f"playwright is not installed ({err}); .ci/setup-browser installs it")
    if not CHROMIUM.exists():
        pytest.skip(f"{CHROMIUM} is missing (.ci/setup-browser installs Debian's chromium)")
    with sync_api.sync_playwright() as p:
        b = p.chromium.launch(executable_path=str(CHROMIUM), args=CHROMIUM_ARGS)
        yield b
        b.close()


class Page:
    """One replay page open in the browser, with its console errors and any network requests."""

    def __init__(self, browser, url: str | None = None, content: str | None = None):
        self.errors: list[str] = []
        self.requests: list[str] = []
        self.page = browser.new_page(viewport={"width": 1280, "height": 640}, device_scale_factor=1)
        self.page.on("pageerror", lambda e: self.errors.append(str(e)))
        self.page.on("console", lambda m: m.type == "error" and self.errors.append(m.text))
        self.page.on("request", lambda r: r.url.startswith(("http:", "https:", "ws:")) and self.requests.append(r.url))
        if url:
            self.page.goto(url)
        else:
            self.page.set_content(content)

    def ready(self, frame=None):
        target = frame or self.page
        target.wait_for_function("window.replay && window.replay.ready || document.body.dataset.error",
                                 timeout=15_000)
        assert target.evaluate("document.body.dataset.error || ''") == ""
        return target

    def rgb(self, x_m: float, y_m: float, spread: int = 1) -> list[tuple[int, int, int]]:
        """Canvas pixels (device pixels) around the world point (x_m, y_m)."""
        return [tuple(p) for p in self.page.evaluate(
            """([x, y, k]) => {
                const [px, py] = window.replay.canvasPixel(x, y);
                const c = document.getElementById('map').getContext('2d');
                const d = c.getImageData(Math.floor(px) - k, Math.floor(py) - k, 2 * k + 1, 2 * k + 1).data;
                const out = []; for (let i = 0; i < d.length; i += 4) out.push([d[i], d[i + 1], d[i + 2]]);
                return out; }""", [x_m, y_m, spread])]

    def panel(self) -> dict[str, str]:
        return self.page.evaluate("""() => ({
            time: document.getElementById('p-time').textContent,
            seconds: document.getElementById('p-seconds').textContent,
            identified: document.getElementById('p-identified').textContent,
            mapped: document.getElementById('p-mapped').textContent,
            modes: Object.fromEntries([...document.querySelectorAll('#p-modes [data-mode]')]
                                      .map((e) => [e.dataset.mode, Number(e.textContent)])),
        })""")

    def close(self):
        assert self.errors == [], self.errors
        assert self.requests == [], f"the page fetched {self.requests}"
        self.page.close()


def hex_rgb(text: str) -> tuple[int, int, int]:
    return tuple(int(text[i: i + 2], 16) for i in (1, 3, 5))


def near(a, b, tol: int = 12) -> bool:
    return all(abs(int(p) - int(q)) <= tol for p, q in zip(a, b))


def clock(s: int) -> str:
    return f"{s // 3600}:{s % 3600 // 60:02d}:{s % 60:02d}"

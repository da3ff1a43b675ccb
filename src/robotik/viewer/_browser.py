"""The headless-Chromium helpers of :mod:`robotik.viewer.browser` (see there)."""

from __future__ import annotations

import base64
import io
import math
import os
import shutil
import tempfile
from collections.abc import Iterator, Sequence
from contextlib import contextmanager
from pathlib import Path
from typing import Any

import numpy as np
from numpy.typing import ArrayLike, NDArray

__all__ = [
    "CHROMIUM_ARGS",
    "CHROMIUM_CANDIDATES",
    "canvas_pixels",
    "find_chromium",
    "launch_chromium",
    "open_page",
    "project",
    "screenshot",
    "set_camera",
    "set_slider",
    "slider_latency",
    "slider_update_latency",
    "wait_for_frames",
]

FloatArray = NDArray[np.float64]

#: Chromium executables tried in order (after the ``ROBOTIK_CHROMIUM`` variable)
CHROMIUM_CANDIDATES = ("chromium-headless-shell", "chromium", "chromium-browser",
                       "google-chrome", "/usr/lib/chromium/chromium-headless-shell",
                       "/usr/lib/chromium/chromium")

#: flags: software WebGL (ANGLE on SwiftShader), no sandbox (CI runs as root), and nothing
#: that reaches out to the network
CHROMIUM_ARGS = ("--no-sandbox", "--use-gl=angle", "--use-angle=swiftshader",
                 "--enable-unsafe-swiftshader", "--no-first-run",
                 "--disable-background-networking", "--disable-component-update",
                 "--disable-sync", "--disable-default-apps", "--disable-extensions",
                 "--metrics-recording-only", "--no-default-browser-check")

# keep the WebGL drawing buffer after each frame, so the canvas can be read back at any
# time (toDataURL, readPixels) and screenshots need no fresh compositor frame
_INIT_SCRIPT = """
(() => {
  const original = HTMLCanvasElement.prototype.getContext;
  HTMLCanvasElement.prototype.getContext = function (type, attributes) {
    if (type === "webgl" || type === "webgl2") {
      attributes = Object.assign({}, attributes || {}, {preserveDrawingBuffer: true});
    }
    return original.call(this, type, attributes);
  };
})();
"""

_MAIN_CANVAS = """() => {
  const all = [...document.querySelectorAll("canvas")];
  return all.reduce((a, b) => (a.width * a.height >= b.width * b.height ? a : b));
}"""


def find_chromium() -> str:
    """The Chromium executable: ``$ROBOTIK_CHROMIUM`` or the first of
    :data:`CHROMIUM_CANDIDATES` found.

    Raises
    ------
    FileNotFoundError
        Saying how to install one (Debian: ``apt-get install chromium-headless-shell``).
    """
    env = os.environ.get("ROBOTIK_CHROMIUM")
    for name in ([env] if env else []) + list(CHROMIUM_CANDIDATES):
        path = shutil.which(name) or (name if os.path.isfile(name) else None)
        if path:
            return path
    raise FileNotFoundError(
        "No Chromium found for the browser tests: install Debian's chromium-headless-shell "
        "(apt-get install -y chromium-headless-shell, or chromium) or set ROBOTIK_CHROMIUM "
        "to a Chromium executable; `playwright install` is not needed (and fails offline)")


@contextmanager
def launch_chromium(*, executable: str | None = None) -> Iterator[Any]:
    """A headless Chromium (playwright ``Browser``) with a fresh profile, closed on exit."""
    from playwright.sync_api import sync_playwright

    path = executable or find_chromium()
    profile = tempfile.mkdtemp(prefix="robotik-chromium-")
    try:
        with sync_playwright() as pw:
            context = pw.chromium.launch_persistent_context(
                profile, executable_path=path, headless=True, args=list(CHROMIUM_ARGS),
                viewport={"width": 900, "height": 650})
            try:
                yield context
            finally:
                context.close()
    finally:
        shutil.rmtree(profile, ignore_errors=True)


def open_page(browser: Any, viewer: Any, *, width: int = 900, height: int = 650,
              timeout: float = 60.0, pixel_ratio: float | None = 1.0) -> Any:
    """Open the viewer in a new page; return once the scene and the GUI are there.

    Waits for the WebGL canvas, the websocket connection (the viewer sees the client) and
    the first slider, and closes viser's "software rendering" notice.

    ``pixel_ratio`` fixes the canvas resolution (viser's ``fixedDpr``); by default 1, one
    canvas pixel per page pixel, so that screenshots and pixel positions stay the same
    during a test. With None the client adapts it to the frame rate, and with a slow
    software renderer it then shrinks the canvas in the middle of a run (seen: 800 to 700
    pixels wide).
    """
    blank = [p for p in browser.pages if p.url == "about:blank"]
    page = blank[0] if blank else browser.new_page()
    page.bring_to_front()  # a page in the background gets no frames (and no screenshots)
    page.set_default_timeout(timeout * 1000)
    page.set_viewport_size({"width": width, "height": height})
    page.add_init_script(_INIT_SCRIPT)
    url = viewer.url if pixel_ratio is None else f"{viewer.url}?fixedDpr={pixel_ratio:g}"
    page.goto(url, timeout=timeout * 1000)
    page.wait_for_function("() => [...document.querySelectorAll('canvas')].some("
                           "(c) => c.width > 0 && c.height > 0)", timeout=timeout * 1000)
    page.wait_for_selector("[role=slider]", state="attached", timeout=timeout * 1000)
    _wait(lambda: len(viewer.server.get_clients()) > 0, timeout)
    close = page.locator("#webgl-software-rendering button")
    if close.count():
        close.first.click()
    wait_for_frames(page)
    return page


def wait_for_frames(page: Any, frames: int = 3) -> None:
    """Wait until the page has rendered ``frames`` more frames and the canvas can be read.

    The first frames of a scene compile its shaders, which takes seconds with software
    WebGL; screenshots taken before that time out.
    """
    page.evaluate("""(n) => new Promise((resolve) => {
      const step = (k) => (k <= 0 ? resolve() : requestAnimationFrame(() => step(k - 1)));
      step(n);
    })""", frames)
    page.evaluate(f"() => ({_MAIN_CANVAS})().toDataURL('image/png').length")


def _wait(condition: Any, timeout: float) -> None:
    import time

    end = time.monotonic() + timeout
    while not condition():
        if time.monotonic() > end:
            raise TimeoutError("Timed out waiting for the viewer page")
        time.sleep(0.05)


def canvas_pixels(page: Any) -> NDArray[np.uint8]:
    """The WebGL canvas as an RGBA image (h, w, 4), read with ``toDataURL``."""
    from PIL import Image

    url = page.evaluate(f"() => ({_MAIN_CANVAS})().toDataURL('image/png')")
    data = base64.b64decode(url.split(",", 1)[1])
    return np.asarray(Image.open(io.BytesIO(data)).convert("RGBA"))


def set_camera(viewer: Any, position: ArrayLike, look_at: ArrayLike, *,
               fov_deg: float = 50.0, timeout: float = 30.0) -> None:
    """Point every open page's camera (and that of pages opened later) at ``look_at``.

    Returns once the clients report the new camera back.
    """
    pos = np.asarray(position, dtype=float)
    target = np.asarray(look_at, dtype=float)
    up = np.array([0.0, 0.0, 1.0])
    fov = math.radians(fov_deg)
    viewer.server.initial_camera.position = tuple(pos)
    viewer.server.initial_camera.look_at = tuple(target)

    def matches(camera: Any) -> bool:
        return bool(np.allclose(camera.position, pos, atol=1e-6)
                    and np.allclose(camera.look_at, target, atol=1e-6)
                    and np.allclose(camera.up_direction, up, atol=1e-6)
                    and abs(float(camera.fov) - fov) < 1e-6)

    # the camera setters update the server's copy at once; the page's camera follows when it
    # has handled the messages and reports its camera back, and a report already on its way
    # can overwrite the server's copy with the old camera meanwhile. So wait for a report
    # from each page that shows the new camera.
    confirmed: dict[int, bool] = {}
    for key, client in viewer.server.get_clients().items():
        if matches(client.camera):
            continue
        confirmed[key] = False

        def report(camera: Any, key: int = key) -> None:
            if key in confirmed and matches(camera):
                confirmed[key] = True

        client.camera.on_update(report)
        client.camera.up_direction = tuple(up)
        client.camera.fov = fov
        client.camera.position = tuple(pos)
        client.camera.look_at = tuple(target)
    _wait(lambda: all(confirmed.values()), timeout)
    for key, client in viewer.server.get_clients().items():
        if key in confirmed and not matches(client.camera):   # an older report came last
            raise TimeoutError("the page's camera did not stay where set_camera put it")


def project(viewer: Any, points: ArrayLike, size: Sequence[int] | None = None) -> FloatArray:
    """Pixel coordinates ``(u, v)`` (right, down) of world points in the first page's view.

    A pinhole camera at ``camera.position`` looking at ``camera.look_at`` with the
    vertical field of view ``camera.fov`` (what three.js's ``PerspectiveCamera`` renders)
    on a canvas of ``size = (width, height)`` pixels (default: the size the page last
    reported; pass the size of the image read back, since the GUI panel can resize the
    canvas).
    """
    client = next(iter(viewer.server.get_clients().values()))
    cam = client.camera
    eye = np.asarray(cam.position, dtype=float)
    forward = np.asarray(cam.look_at, dtype=float) - eye
    forward /= np.linalg.norm(forward)
    up = np.asarray(cam.up_direction, dtype=float)
    right = np.cross(forward, up)
    right /= np.linalg.norm(right)
    true_up = np.cross(right, forward)
    p = np.asarray(points, dtype=float).reshape(-1, 3) - eye
    x, y, z = p @ right, p @ true_up, p @ forward
    w, h = ((float(cam.image_width), float(cam.image_height)) if size is None
            else (float(size[0]), float(size[1])))
    f = 0.5 * h / math.tan(0.5 * float(cam.fov))
    return np.stack([0.5 * w + f * x / z, 0.5 * h - f * y / z], axis=-1)


_SLIDER_INPUT = r"""(label) => {
  const same = (e) => e.textContent.replace(/\s+/g, " ").trim() === label;
  const all = [...document.querySelectorAll("*")].filter(
    (e) => same(e) && ![...e.children].some(same));
  if (!all.length) { throw new Error("no GUI element labelled " + label); }
  let row = all[0];
  const visible = (r) => r.querySelector("input:not([type=hidden])");
  while (row && !(row.querySelector("[role=slider]") && visible(row))) {
    row = row.parentElement;
  }
  if (!row) { throw new Error("no slider labelled " + label); }
  return visible(row);
}"""


def set_slider(page: Any, label: str, value: float) -> None:
    """Type ``value`` into the number field of the GUI slider labelled ``label``
    (as a person does: select, type, Enter)."""
    field = page.evaluate_handle(_SLIDER_INPUT, label).as_element()
    if field is None:
        raise ValueError(f"Expected a slider labelled {label!r} on the page")
    field.click(click_count=3)
    field.fill(f"{value:g}")
    field.press("Enter")


_LATENCY = """async ([label, value, region, timeoutMs]) => {
  const field = (SLIDER_INPUT)(label);
  const canvas = (MAIN_CANVAS)();
  const gl = canvas.getContext("webgl2") || canvas.getContext("webgl");
  const [x0, y0, w, h] = region;
  const read = () => {
    const buf = new Uint8Array(w * h * 4);
    gl.readPixels(x0, canvas.height - y0 - h, w, h, gl.RGBA, gl.UNSIGNED_BYTE, buf);
    return buf;
  };
  const frame = () => new Promise((r) => requestAnimationFrame(r));
  await frame();
  const before = read();
  const setter = Object.getOwnPropertyDescriptor(HTMLInputElement.prototype, "value").set;
  const t0 = performance.now();
  setter.call(field, String(value));
  field.dispatchEvent(new Event("input", {bubbles: true}));
  field.dispatchEvent(new KeyboardEvent("keydown", {key: "Enter", bubbles: true}));
  while (performance.now() - t0 < timeoutMs) {
    await frame();
    const now = read();
    let changed = 0;
    for (let i = 0; i < now.length; i += 4) {
      if (Math.abs(now[i] - before[i]) + Math.abs(now[i + 1] - before[i + 1]) > 30) {
        changed += 1;
      }
    }
    if (changed > 3) { return performance.now() - t0; }
  }
  return -1;
}""".replace("SLIDER_INPUT", _SLIDER_INPUT).replace("MAIN_CANVAS", _MAIN_CANVAS)


def slider_latency(page: Any, label: str, values: Sequence[float],
                   region: Sequence[int] | None = None, *, timeout: float = 5.0,
                   ) -> FloatArray:
    """Milliseconds from typing a slider value in the page to the first frame that shows
    the moved robot, one per value (measured in the page with ``performance.now()``).

    The value goes into the slider's number field (an input event, as typing), the
    viewer's Python callback moves the scene nodes, and the page renders frames until
    pixels in ``region`` (x, y, w, h in canvas pixels; default: the whole canvas) differ
    from the frame before the change. -1 where nothing changed within ``timeout``.
    """
    if region is None:
        size = page.evaluate(f"() => {{ const c = ({_MAIN_CANVAS})(); "
                             f"return [c.width, c.height]; }}")
        region = (0, 0, int(size[0]), int(size[1]))
    out = [page.evaluate(_LATENCY, [label, float(v), [int(r) for r in region],
                                    1000.0 * timeout]) for v in values]
    return np.asarray(out, dtype=float)


_TYPE_VALUE = """([label, value]) => {
  const field = (SLIDER_INPUT)(label);
  const setter = Object.getOwnPropertyDescriptor(HTMLInputElement.prototype, "value").set;
  const t0 = performance.timeOrigin + performance.now();
  setter.call(field, String(value));
  field.dispatchEvent(new Event("input", {bubbles: true}));
  field.dispatchEvent(new KeyboardEvent("keydown", {key: "Enter", bubbles: true}));
  return t0;
}""".replace("SLIDER_INPUT", _SLIDER_INPUT)


def slider_update_latency(page: Any, viewer: Any, label: str, values: Sequence[float], *,
                          timeout: float = 5.0) -> FloatArray:
    """Milliseconds from typing a slider value in the page to the moment the viewer has
    sent the moved scene to the browser, one per value.

    The part of :func:`slider_latency` that robotik and viser control: the input event,
    the websocket message to Python, the viewer's callback (forward kinematics, read-out,
    scene nodes) and the flush of the scene update. What follows, the browser rendering
    the frame, is the graphics card's work (with software WebGL in a headless browser,
    hundreds of milliseconds for meshes). Both ends read the same system clock: the page
    ``performance.timeOrigin + performance.now()``, Python ``time.time()``.

    Raises
    ------
    TimeoutError
        If the viewer sent nothing within ``timeout`` seconds of a value.
    """
    out = []
    for v in values:
        t0 = float(page.evaluate(_TYPE_VALUE, [label, float(v)])) / 1000.0
        _wait(lambda t0=t0: viewer.sent_at is not None and viewer.sent_at > t0, timeout)
        out.append(1000.0 * (viewer.sent_at - t0))
    return np.asarray(out, dtype=float)


def screenshot(page: Any, path: str | os.PathLike[str]) -> Path:
    """Save the page (scene and GUI) as a PNG; returns the path."""
    target = Path(path)
    page.screenshot(path=str(target))
    return target

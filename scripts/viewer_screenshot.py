"""Rerun's web viewer in headless Chromium, showing praxis recordings (docs/viewer.md).

For a reach, a push and a pitch: record an `.rrd` with the praxis CLI (built with
`--features viewer`), serve it with `rerun --serve-web`, send a blueprint that fills the
viewer with the 3-D view, open the page in headless Chromium (Playwright, Debian's
chromium, WebGL on SwiftShader), take a screenshot and check that it shows the robot: the
arm's dark hand and base links must cover part of the view, which a blank or failed
canvas does not. Exits 0 when all three pass, 1 when one is blank, 77 when WebGL is
unavailable (the check is then skipped, with the reason printed).

Run by scripts/test_viewer.sh; `--docs` writes the screenshots to docs/figures/.
"""

from __future__ import annotations

import argparse
import socket
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
import rerun.blueprint as rrb
import rerun_cli
from PIL import Image
from playwright.sync_api import sync_playwright

CHROMIUM_ARGS = [
    "--no-sandbox",
    "--use-angle=swiftshader",
    "--enable-unsafe-swiftshader",
    "--ignore-gpu-blocklist",
    "--disable-background-networking",
    "--disable-component-update",
    "--disable-sync",
    "--no-first-run",
    "--disable-quic",
]

SCENES = {
    "reach": ["env", "run", "PandaReach-v3", "--policy", "expert", "--episodes", "1", "--seed", "2"],
    "push": ["env", "run", "PandaPush-v3", "--policy", "expert", "--episodes", "1", "--seed", "1"],
    "pitch": ["env", "run", "Pitch-v0", "--episodes", "1", "--seed", "0"],
}


def free_port() -> int:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


def wait_for(port: int, seconds: float = 30.0) -> None:
    end = time.time() + seconds
    while time.time() < end:
        with socket.socket() as s:
            if s.connect_ex(("127.0.0.1", port)) == 0:
                return
        time.sleep(0.2)
    raise RuntimeError(f"nothing listens on port {port} after {seconds} s")


def robot_pixels(png: Path) -> int:
    """Pixels of the robot in the 3-D view (the page without its top and bottom bars):
    neutral grey, as its links are (white arm links, dark hand and base, shaded), where
    Rerun's background is a tinted gradient."""
    img = np.asarray(Image.open(png).convert("RGB")).astype(int)
    h = img.shape[0]
    mid = img[h // 8 : h * 7 // 8]
    top, spread = mid.max(axis=2), mid.max(axis=2) - mid.min(axis=2)
    grey = spread < 12
    return int((grey & (((top > 20) & (top < 110)) | (top > 228))).sum())


def shoot(rrd: Path, out: Path, wait: float) -> tuple[int, list[str]]:
    viewer = Path(rerun_cli.__file__).parent / "rerun"
    # The blueprint: the 3-D view of the world alone, the panels folded away.
    blueprint = rrd.with_suffix(".rbl")
    rrb.Blueprint(rrb.Spatial3DView(origin="/world"), collapse_panels=True).save("praxis", str(blueprint))
    grpc, web = free_port(), free_port()
    server = subprocess.Popen(
        [str(viewer), "--serve-web", str(rrd), str(blueprint), "--port", str(grpc), "--web-viewer-port", str(web)],
        stdout=subprocess.DEVNULL,
        stderr=subprocess.DEVNULL,
    )
    console: list[str] = []
    try:
        wait_for(grpc)
        wait_for(web)
        url = f"http://127.0.0.1:{web}/?url=rerun%2Bhttp%3A%2F%2F127.0.0.1%3A{grpc}%2Fproxy"
        with sync_playwright() as p:
            browser = p.chromium.launch(executable_path="/usr/bin/chromium", headless=True, args=CHROMIUM_ARGS)
            page = browser.new_page(viewport={"width": 1280, "height": 800})
            page.on("console", lambda m: console.append(m.text))
            page.goto(url)
            time.sleep(wait)
            page.screenshot(path=str(out))
            webgl = page.evaluate("() => !!document.createElement('canvas').getContext('webgl2')")
            browser.close()
        if not webgl:
            raise SystemExit(77)
        return robot_pixels(out), console
    finally:
        server.kill()
        server.wait(timeout=10)


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--praxis", default="target/debug/praxis", help="a praxis binary built with --features viewer")
    ap.add_argument("--out", default="target/viewer-shots", help="folder of the recordings and screenshots")
    ap.add_argument("--docs", action="store_true", help="also copy the screenshots to docs/figures/viewer_*.png")
    ap.add_argument("--wait", type=float, default=25.0, help="seconds the page loads before the screenshot")
    ap.add_argument("--min-pixels", type=int, default=400, help="robot pixels a screenshot must show")
    a = ap.parse_args()
    out = Path(a.out)
    out.mkdir(parents=True, exist_ok=True)
    failed = []
    for name, args in SCENES.items():
        rrd = out / f"{name}.rrd"
        rrd.unlink(missing_ok=True)
        subprocess.run([a.praxis, *args, "--rrd", str(rrd)], check=True, stdout=subprocess.DEVNULL)
        png = out / f"viewer_{name}.png"
        try:
            n, console = shoot(rrd, png, a.wait)
        except SystemExit as e:
            if e.code == 77:
                print("skipped: this Chromium has no WebGL 2 (SwiftShader), so the web viewer cannot draw")
                return 77
            raise
        ok = n >= a.min_pixels
        print(f"{name}: {png} shows {n} robot pixels ({'ok' if ok else 'BLANK'})")
        if not ok:
            failed.append(name)
            print("\n".join(console[-20:]))
        if a.docs:
            Path("docs/figures").mkdir(parents=True, exist_ok=True)
            # A 256-colour palette keeps each page small in the repository.
            Image.open(png).convert("RGB").quantize(256).save(Path("docs/figures") / png.name, optimize=True)
    return 1 if failed else 0


if __name__ == "__main__":
    sys.exit(main())

"""Open the web designer in headless Chromium and save the screenshots that docs/web.md shows.

    python examples/web_designer.py [OUT.png [TEST.png]]
        # default: docs/img/web-designer.png, and the paper's test run on a two-layer
        # juggler outer spring in docs/img/web-paper-test.png (its stiffness panel)

Needs Debian's ``chromium`` (``apt-get install chromium``) and Playwright's
Python package; the browser tests (tests/test_web_browser.py) use the same
functions, so the picture in the docs is the one the test suite takes.
"""

from __future__ import annotations

import shutil
import sys
import tempfile
from pathlib import Path
from typing import Any

# the network is closed here: no background fetches, no first-run pages, no GPU
CHROMIUM_ARGS = ["--headless", "--no-sandbox", "--disable-gpu", "--disable-quic", "--no-first-run",
                 "--disable-background-networking", "--disable-component-update", "--disable-sync"]
VIEWPORT = {"width": 1400, "height": 1050}


def chromium_path() -> str:
    found = shutil.which("chromium") or shutil.which("chromium-browser")
    if not found:
        raise RuntimeError("Debian's chromium is not installed (apt-get install -y chromium)")
    return found


def launch(playwright: Any) -> Any:
    """A headless Chromium with a fresh profile folder (removed when the browser closes)."""
    profile = tempfile.mkdtemp(prefix="rebo-chromium-")
    context = playwright.chromium.launch_persistent_context(profile, executable_path=chromium_path(),
                                                            args=CHROMIUM_ARGS, headless=True, viewport=VIEWPORT,
                                                            accept_downloads=True)
    context.on("close", lambda _: shutil.rmtree(profile, ignore_errors=True))
    return context


def wait_idle(page: Any, timeout_ms: float = 60000) -> None:
    """Until every request the page made for the current design has been answered and drawn."""
    page.wait_for_function("document.body.dataset.state === 'idle'", timeout=timeout_ms)


def open_designer(page: Any, url: str) -> None:
    page.goto(url)
    wait_idle(page)


def screenshot(page: Any, path: str | Path) -> Path:
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    page.screenshot(path=str(path), full_page=True)
    return path


def run_paper_test(page: Any, preset: str = "juggler-outer", layers: int = 2) -> Any:
    """Solve the physics model for ``preset`` with ``layers`` layers, then run the paper's test on it;
    the physics model's block (a Playwright locator)."""
    page.select_option("#preset", preset)
    wait_idle(page)
    page.fill("#f-shared-n_layers", str(layers))
    for button in ("[data-solve]", '[data-protocol="paper"]'):
        page.wait_for_timeout(50)
        wait_idle(page, timeout_ms=300_000)
        page.locator(f'#stiffness [data-model="physics"] {button}').first.click()
    page.wait_for_timeout(50)
    wait_idle(page, timeout_ms=300_000)
    return page.locator('#stiffness [data-model="physics"]')


def main(out: str = "docs/img/web-designer.png", test_out: str = "docs/img/web-paper-test.png") -> None:
    from playwright.sync_api import sync_playwright

    from rebo_fold.server.background import serve_in_background

    with serve_in_background() as url, sync_playwright() as playwright:
        browser = launch(playwright)
        page = browser.new_page()
        open_designer(page, url)
        print(screenshot(page, out))
        run_paper_test(page)
        Path(test_out).parent.mkdir(parents=True, exist_ok=True)
        page.locator("#stiffness-panel").screenshot(path=test_out)
        print(test_out)
        browser.close()


if __name__ == "__main__":
    main(*sys.argv[1:])

"""The designer page in a real headless Chromium (Debian's ``chromium`` driven by Playwright).

These tests are required, not optional: without the browser they fail with
the line that says how to install it (``.ci/run`` does).
"""

from __future__ import annotations

import importlib.util
import io
import json
import re
import zipfile
from dataclasses import replace
from pathlib import Path
from urllib.parse import urlparse

import ezdxf
import pytest
from optional_parts import missing
from typer.testing import CliRunner

from rebo_fold.cli import app as cli_app
from rebo_fold.server.background import serve_in_background

ROOT = Path(__file__).resolve().parent.parent
_spec = importlib.util.spec_from_file_location("web_designer", ROOT / "examples" / "web_designer.py")
assert _spec and _spec.loader
designer = importlib.util.module_from_spec(_spec)
_spec.loader.exec_module(designer)


@pytest.fixture(scope="module")
def url():
    with serve_in_background() as base:
        yield base


@pytest.fixture(scope="module")
def browser():
    from playwright.sync_api import sync_playwright

    try:
        designer.chromium_path()
    except RuntimeError as exc:
        missing("chromium", str(exc))
    with sync_playwright() as playwright:
        context = designer.launch(playwright)
        yield context
        context.close()


# Chromium logs every answer with an error status as a console error of its own ("Failed to load resource: the
# server responded with a status of 422 (...)"), whatever the page does with it: a refusal is such an answer.
HTTP_ERROR_LOG = re.compile(r"Failed to load resource: the server responded with a status of (\d+)")


class Watched:
    """A page with every console message, page error and request it made."""

    def __init__(self, page, base: str) -> None:
        self.page, self.base = page, base
        self.console: list[tuple[str, str]] = []
        self.errors: list[str] = []
        self.requests: list[str] = []
        page.on("console", lambda m: self.console.append((m.type, m.text)))
        page.on("pageerror", lambda e: self.errors.append(str(e)))
        page.on("request", lambda r: self.requests.append(r.url))

    def console_errors(self) -> list[str]:
        """The page's errors: console errors and uncaught exceptions, but not the browser's log line for an
        answer with an error status (each test checks what the page made of those: ``http_errors``)."""
        return [text for kind, text in self.console if kind == "error" and not HTTP_ERROR_LOG.match(text)] + self.errors

    def http_errors(self) -> set[int]:
        """The error statuses the browser logged (a refusal is 422)."""
        return {int(m[1]) for kind, text in self.console if kind == "error" and (m := HTTP_ERROR_LOG.match(text))}

    def foreign_requests(self) -> list[str]:
        here = urlparse(self.base).netloc
        return [u for u in self.requests if urlparse(u).scheme not in ("blob", "data") and urlparse(u).netloc != here]


@pytest.fixture
def watched(browser, url):
    page = browser.new_page()
    w = Watched(page, url)
    designer.open_designer(page, url)
    yield w
    page.close()


def single_layer(page, cone_angle: float = 35.0) -> None:
    """Switch the page to one layer (the specimen preset) and wait for it to draw."""
    page.select_option("#preset", "specimen-35")
    designer.wait_idle(page)
    if cone_angle != 35.0:
        page.fill("#f-shared-cone_angle_deg", str(cone_angle))
        page.wait_for_timeout(50)
        designer.wait_idle(page)


def settle(page) -> None:
    """After an edit: past the page's debounce, then until every answer is in."""
    page.wait_for_timeout(50)
    designer.wait_idle(page)


def panel_classes(page) -> dict[str, str]:
    return dict(page.eval_on_selector_all(".panel", "ps => ps.map(p => [p.id, p.className])"))


def stiffness_of(page) -> float:
    return float(page.get_attribute("#stiffness [data-stiffness]", "data-stiffness"))


def pattern_lines(page) -> str:
    return page.eval_on_selector("#patterns", "el => [...el.querySelectorAll('line, path, polyline')]"
                                              ".map(l => l.outerHTML).join('')")


def test_the_page_loads_the_juggler_with_everything_drawn_and_nothing_from_outside(watched, tmp_path):
    page = watched.page
    assert page.get_attribute("#status", "class") == "status ok"
    assert page.eval_on_selector_all("#patterns figure", "fs => fs.map(f => f.dataset.part)") == ["outer", "inner"]
    legend = page.eval_on_selector_all("#legend [data-operation]", "xs => xs.map(x => x.dataset.operation)")
    assert {"cut", "mountain", "valley"} <= set(legend)
    assert page.inner_text("#derived").count("80.0") == 2                       # rest length of both layers
    assert stiffness_of(page) == pytest.approx(1036.6, abs=0.05)
    assert page.locator("#fold3d .gl-container canvas, #fold3d canvas").count() >= 1
    assert "rebo pattern --preset juggler" in page.inner_text("#command")
    assert watched.foreign_requests() == []
    assert watched.console_errors() == []
    shot = designer.screenshot(page, tmp_path / "web-designer.png")
    assert shot.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n" and shot.stat().st_size > 50_000


def test_dragging_the_cone_angle_slider_redraws_the_pattern_and_the_stiffness(watched):
    page = watched.page
    single_layer(page)
    before = (pattern_lines(page), stiffness_of(page), page.input_value("#f-shared-cone_angle_deg"))
    slider = page.locator("#f-shared-cone_angle_deg-slider")
    box = slider.bounding_box()
    page.mouse.move(box["x"] + box["width"] * 0.375, box["y"] + box["height"] / 2)   # about the 35 deg thumb
    page.mouse.down()
    for step in range(1, 6):                           # a real drag: several input events, one debounced update
        page.mouse.move(box["x"] + box["width"] * (0.375 - 0.02 * step), box["y"] + box["height"] / 2)
    page.mouse.up()
    page.wait_for_timeout(50)
    designer.wait_idle(page)
    angle = float(page.input_value("#f-shared-cone_angle_deg"))
    assert angle < 35.0
    after = (pattern_lines(page), stiffness_of(page))
    assert after[0] != before[0]
    assert after[1] < before[1]                                  # the paper's law: stiffer with the cone angle
    expected = 16.0571 * angle - 43.7143                          # K for the specimen geometry
    assert after[1] == pytest.approx(expected, abs=0.05)
    assert watched.console_errors() == []


def test_the_rest_is_asked_for_once_the_pattern_has_answered(watched):
    """The server's jobs share one interpreter and the plots this page's one thread: the pattern goes first."""
    page = watched.page
    single_layer(page)
    page.evaluate("() => performance.clearResourceTimings()")
    page.fill("#f-shared-cone_angle_deg", "33.3")
    settle(page)
    timings = page.evaluate("() => Object.fromEntries(performance.getEntriesByType('resource')"
                            ".filter(e => e.name.includes('/api/'))"
                            ".map(e => [e.name.split('/api/')[1], [e.startTime, e.responseEnd]]))")
    assert {"info", "pattern", "fold/mesh", "stiffness"} <= set(timings)
    pattern_done = timings["pattern"][1]
    assert all(timings[path][0] >= pattern_done for path in ("info", "fold/mesh", "stiffness"))
    assert page.get_attribute("#status", "class") == "status ok"
    assert watched.console_errors() == []


def test_an_infeasible_spec_shows_the_message_and_the_nearest_feasible_value(watched, url):
    import httpx

    page = watched.page
    single_layer(page, cone_angle=5)
    status = page.locator("#status")
    assert status.get_attribute("class") == "status bad"
    expected = httpx.post(url + "api/info", json={"cone_angle_deg": 5, "base_side_mm": 20, "tuck_mm": 6}).json()
    # the toolkit's words with the page's labels: "= 5 deg ... for base_side 20 mm" -> "= 5° ... for base side a 20 mm"
    assert expected["message"].startswith("= 5 deg leaves a smaller polygon side of")
    assert status.inner_text().startswith("Cannot fold: Cone angle β = 5° leaves a smaller polygon side of")
    assert "for base side a 20 mm, layer height dz 10 mm, sides n_r 6" in status.inner_text()
    values = re.findall(r"\d+(?:\.\d+)?", expected["feasible"])              # cone_angle >= 16.5, or ...
    assert page.inner_text("#status .feasible") == ("Nearest feasible: cone angle β ≥ {} use {} or base side a ≥ {} "
                                                    "use {} or layer height dz ≤ {} use {}").format(*(v for v in values
                                                                                                   for _ in "ab"))
    assert page.locator('.field.invalid[data-field="cone_angle_deg"]').count() == 1
    page.fill("#f-shared-cone_angle_deg", "30")                       # and back to a spring that folds
    page.wait_for_timeout(50)
    designer.wait_idle(page)
    assert status.get_attribute("class") == "status ok"


def test_the_dxf_button_downloads_the_cli_dxf(watched, tmp_path, monkeypatch):
    page = watched.page
    single_layer(page, cone_angle=32)
    with page.expect_download() as info:
        page.click('button[data-download="pattern:dxf"]')
    download = info.value
    assert download.suggested_filename == "rebo-single.dxf"      # a changed preset: the CLI's default stem
    saved = tmp_path / "page.dxf"
    download.save_as(saved)
    doc = ezdxf.readfile(saved)
    assert doc.header["$INSUNITS"] == 4
    assert not doc.audit().has_errors
    monkeypatch.chdir(tmp_path)
    res = CliRunner().invoke(cli_app, ["pattern", "--cone-angle", "32", "--tuck", "6", "--format", "dxf",
                                       "--out", "cli"])
    assert res.exit_code == 0, res.output
    assert saved.read_bytes() == (tmp_path / "cli" / "rebo-single.dxf").read_bytes()


def test_the_zip_bundle_shows_busy_and_is_the_cli_zip(watched, tmp_path, monkeypatch):
    page = watched.page
    with page.expect_download(timeout=120000) as info:
        page.click('button[data-download="build:zip"]')
        page.wait_for_selector("#busy", state="visible")          # a build takes seconds: the page says so
    assert info.value.suggested_filename == "juggler.zip"
    saved = tmp_path / "page.zip"
    info.value.save_as(saved)
    designer.wait_idle(page)
    assert page.is_hidden("#busy")
    monkeypatch.chdir(tmp_path)
    res = CliRunner().invoke(cli_app, ["build", "--preset", "juggler", "--zip", "--out", "cli"])
    assert res.exit_code == 0, res.output
    assert saved.read_bytes() == (tmp_path / "cli" / "juggler.zip").read_bytes()
    with zipfile.ZipFile(io.BytesIO(saved.read_bytes())) as zf:
        manifest = json.loads(zf.read("juggler/manifest.json"))
    assert manifest["units"]["length"] == "mm"


def test_a_slow_model_is_solved_when_asked_for_and_not_on_every_change(watched):
    from rebo_fold import jobs
    from rebo_fold.pattern.presets import preset
    from rebo_fold.stiffness.physics.model import PhysicsModel

    page = watched.page
    bodies: list[str] = []
    page.on("request", lambda r: bodies.append(r.post_data or "") if "/api/stiffness" in r.url else None)
    single_layer(page)                                      # specimen-35: the law answers at once
    physics = page.locator('#stiffness [data-model="physics"]')
    assert physics.locator("[data-solve]").count() == 1 and physics.locator("[data-stiffness]").count() == 0
    assert not any('"physics"' in b for b in bodies)        # nobody asked: no solve of seconds
    physics.locator("[data-solve]").click()
    page.wait_for_timeout(50)
    designer.wait_idle(page)
    shown = float(physics.locator("[data-stiffness]").get_attribute("data-stiffness"))
    report = jobs.stiffness(preset("specimen-35"), model=PhysicsModel()).report
    expected = report["prediction"]
    assert shown == pytest.approx(expected["stiffness_N_per_m"], rel=1e-9)
    band = physics.locator(".interval")                     # the K's interval is shown beside it
    assert float(band.get_attribute("data-low")) == pytest.approx(report["physics"]["interval"]["low_N_per_m"])
    assert "1 sigma" in band.inner_text()
    assert physics.locator(".caveat").inner_text() == report["physics"]["caveat"]["text"]   # and what it is not yet
    assert stiffness_of(page) == pytest.approx(16.0571 * 35 - 43.7143, abs=0.05)    # the law's block stays
    asked = len(bodies)
    page.fill("#f-shared-cone_angle_deg", "33")             # a new design: the old answer is not shown for it
    page.wait_for_timeout(50)
    designer.wait_idle(page)
    assert physics.locator("[data-solve]").count() == 1 and physics.locator("[data-stiffness]").count() == 0
    assert not any('"physics"' in b for b in bodies[asked:])
    assert watched.console_errors() == []


def test_the_paper_s_test_runs_on_the_physics_model_when_asked_for(watched):
    """Beside the physics model's K, a button runs the paper's test (as --protocol paper): its fitted K, the
    Hookean share and its interval are shown, and its record is drawn on the force-stroke plot."""
    from rebo_fold import jobs
    from rebo_fold.pattern.presets import preset
    from rebo_fold.stiffness.physics.model import PhysicsModel

    page = watched.page
    page.select_option("#preset", "juggler-outer")
    designer.wait_idle(page)
    physics = page.locator('#stiffness [data-model="physics"]')
    assert physics.locator('[data-protocol="paper"]').count() == 0      # not before the model is solved
    designer.run_paper_test(page, "juggler-outer", 2)                    # two 1-layer units: a test of seconds
    test = physics.locator(".virtual-test")
    # the server ran it in this process, so the reference reuses its unit path
    expected = jobs.stiffness(replace(preset("juggler-outer"), n_layers=2), model=PhysicsModel(),
                              protocol="paper").report["protocol"]
    assert float(test.get_attribute("data-stiffness")) == pytest.approx(expected["stiffness_N_per_m"], rel=1e-9)
    assert float(test.get_attribute("data-hookean")) == pytest.approx(expected["hookean_fraction_of_travel"])
    assert float(test.locator(".interval").get_attribute("data-low")) == pytest.approx(
        expected["interval"]["low_N_per_m"])
    band = test.locator(".interval").inner_text()                        # each term, and what is not in it
    assert f"calibration {100 * expected['interval']['relative_calibration']:.1f} %" in band
    assert "mesh level shapes the record" in band, band
    assert "record ends at" in test.inner_text() and physics.locator("[data-protocol]").count() == 0
    names = page.evaluate("() => document.getElementById('curve').data.map((t) => t.name)")
    assert "the paper's test: its record" in names, names
    assert "The paper's test on" in page.inner_text("#curve-summary")
    # the lines are each model's K on the paper's shape, and the note says where the model's own record leaves it
    note = page.inner_text("#curve-note")
    assert "linear over 80 % of the travel" in note and "not each model's own path" in note, note
    assert f"leaves its line after {100 * expected['hookean_fraction_of_travel']:.0f} % of the travel" in note, note
    # the legend's long names and the "usable stroke" label do not cover each other (nor the plotted area)
    boxes = page.evaluate("""() => Object.fromEntries(['.legend', '.annotation', '.nsewdrag', '.xtitle'].map((q) => {
        const r = document.querySelector('#curve ' + q).getBoundingClientRect();
        return [q, [r.left, r.top, r.right, r.bottom]]; }))""")
    legend = boxes.pop(".legend")
    assert all(legend[2] <= b[0] or b[2] <= legend[0] or legend[3] <= b[1] or b[3] <= legend[1]
               for b in boxes.values()), (legend, boxes)
    curve_box = page.locator("#curve").bounding_box()
    assert curve_box and curve_box["y"] - 1 <= legend[1] and legend[3] <= curve_box["y"] + curve_box["height"] + 1
    assert watched.console_errors() == []


def test_the_folded_spring_rotates_without_console_errors(watched):
    page = watched.page
    eye = "() => ({...document.getElementById('fold3d')._fullLayout.scene.camera.eye})"
    before = page.evaluate(eye)
    view = page.locator("#fold3d")
    view.scroll_into_view_if_needed()                   # the mouse reaches only what is on screen
    box = view.bounding_box()
    cx, cy = box["x"] + box["width"] / 2, box["y"] + box["height"] / 2
    page.mouse.move(cx, cy)
    page.mouse.down()
    for step in range(1, 11):
        page.mouse.move(cx + 15 * step, cy + 4 * step)
    page.mouse.up()
    page.wait_for_timeout(200)
    after = page.evaluate(eye)
    assert after != before
    # the rotation survives the next update (the view keeps the user's camera)
    page.fill("#f-shared-n_layers", "9")
    page.wait_for_timeout(50)
    designer.wait_idle(page)
    kept = page.evaluate(eye)
    assert kept == pytest.approx(after)
    assert watched.console_errors() == []


def test_the_api_docs_render_offline(browser, url):
    page = browser.new_page()
    w = Watched(page, url)
    page.goto(url + "docs")
    page.wait_for_selector(".swagger-ui .info .title", timeout=30000)
    assert "rebo_fold" in page.inner_text(".swagger-ui .info .title")
    assert page.locator(".opblock-summary-path").filter(has_text="/api/pattern").count() >= 1
    assert w.foreign_requests() == []
    assert w.console_errors() == []
    page.close()


def test_an_error_reply_without_the_refusal_fields_is_a_status_line_not_an_exception(watched):
    page = watched.page
    status = page.locator("#status")
    # a download whose file answers HTTP 500 with a plain body (no JSON, no field)
    page.route("**/api/pattern/files/**", lambda route: route.fulfill(status=500, body="Internal Server Error",
                                                                        content_type="text/plain"))
    page.click('button[data-download="pattern:svg"]')
    settle(page)
    assert status.get_attribute("class") == "status bad"
    assert status.inner_text() == ("The server failed on the SVG file (HTTP 500 Internal Server Error: Internal Server "
                                   "Error); the design may be fine, try again.")
    assert not page.is_disabled('button[data-download="pattern:svg"]')
    assert panel_classes(page)["pattern-panel"] == "panel"               # the pictures are still this design's
    page.unroute("**/api/pattern/files/**")
    # a panel's request answered with JSON that has none of a refusal's fields
    page.route("**/api/info", lambda route: route.fulfill(status=500, body="{}", content_type="application/json"))
    page.fill("#f-shared-n_layers", "9")
    settle(page)
    assert status.get_attribute("class") == "status bad"
    assert status.inner_text().startswith("The server failed on this design (HTTP 500")
    assert panel_classes(page)["derived-panel"] == "panel stale"           # its numbers are the old design's
    assert "out of date" in page.inner_text("#derived-panel h2")
    assert panel_classes(page)["pattern-panel"] == "panel"
    page.unroute("**/api/info")
    # and a 422 that is not the API's shape (say, from a proxy)
    page.route("**/api/fold/mesh", lambda route: route.fulfill(status=422, body='{"detail": "no"}',
                                                              content_type="application/json"))
    page.fill("#f-shared-n_layers", "10")
    settle(page)
    assert status.inner_text().startswith("The server failed on the folded spring (HTTP 422")
    assert "no" in status.inner_text()
    assert panel_classes(page)["fold-panel"] == "panel stale"
    page.unroute("**/api/fold/mesh")
    page.fill("#f-shared-n_layers", "8")
    settle(page)
    assert status.get_attribute("class") == "status ok"
    assert set(panel_classes(page).values()) == {"panel"}
    assert watched.http_errors() == {422, 500}
    assert watched.console_errors() == []


def test_a_work_bound_refusal_turns_the_status_red_and_greys_what_is_out_of_date(watched):
    page = watched.page
    status = page.locator("#status")
    page.select_option("#preset", "juggler-outer")
    designer.wait_idle(page)
    page.fill("#f-shared-n_sides", "64")
    page.fill("#f-shared-n_layers", "1000")
    settle(page)
    # /api/info answers (its numbers are this design's), /api/pattern and /api/fold/mesh refuse it
    assert status.get_attribute("class") == "status bad"
    assert status.inner_text().startswith("Cannot make the crease pattern: Layers n_l: asks for 64,000 pattern cells")
    assert "use fewer layers n_l or sides n_r" in status.inner_text()
    assert page.get_attribute("#f-shared-n_layers", "aria-invalid") == "true"
    panels = panel_classes(page)
    assert panels["pattern-panel"] == panels["fold-panel"] == "panel stale"
    assert panels["derived-panel"] == "panel"
    assert "10000.0" in page.inner_text("#derived")                         # rest length of 1000 layers
    assert "out of date: refused for this design" in page.inner_text("#pattern-panel h2")
    assert page.get_attribute("#pattern-panel", "aria-busy") == "false"

    # a late refusal of an older design does not speak for the newer one
    held = []
    page.route("**/api/pattern", lambda route: held.append(route) if '"n_sides": 63' in (route.request.post_data or "")
               .replace('":', '": ') else route.continue_())
    page.fill("#f-shared-n_sides", "63")
    for _ in range(600):
        if held:
            break
        page.wait_for_timeout(50)
    assert held, "the page did not ask for the 63-sided pattern"
    page.fill("#f-shared-n_sides", "6")
    page.fill("#f-shared-n_layers", "8")
    page.wait_for_function("document.querySelector('#status').className === 'status ok' && "
                           "document.querySelector('#pattern-panel').getAttribute('aria-busy') === 'false'",
                           timeout=60000)
    held[0].continue_()                                  # the 63 x 1000 pattern: a refusal, after the 6 x 8 answers
    settle(page)
    assert status.get_attribute("class") == "status ok"
    assert set(panel_classes(page).values()) == {"panel"}
    assert page.input_value("#preset") == "juggler-outer"                   # the preset's values again: its name
    assert page.eval_on_selector_all("#patterns figure", "fs => fs.length") == 1
    assert watched.http_errors() == {422}
    assert watched.console_errors() == []


def test_a_number_box_without_a_number_is_marked_and_nothing_is_sent(watched):
    page = watched.page
    status = page.locator("#status")
    box = "#f-outer-cone_angle_deg"                                          # the juggler: a double design
    for typed in ("", "1e", "3-"):
        asked = len(watched.requests)
        page.click(box)
        page.keyboard.press("Control+A")
        page.keyboard.press("Backspace")
        page.keyboard.type(typed)
        page.wait_for_timeout(400)                                          # well past the debounce
        designer.wait_idle(page)
        assert page.input_value(box) == ""                                  # what a number box says of "1e"
        assert [u for u in watched.requests[asked:] if "/api/" in u] == []  # nothing sent for it
        assert status.get_attribute("class") == "status bad"
        assert status.inner_text() == "Outer cone angle β needs a number; nothing is sent until it has one."
        assert page.get_attribute(box, "aria-invalid") == "true"
        assert page.locator("#group-outer .field.invalid").count() == 1
        assert page.locator(".field.invalid").count() == 1
        assert set(panel_classes(page).values()) == {"panel stale"}
    page.fill(box, "45")
    settle(page)
    assert status.get_attribute("class") == "status ok"
    assert page.get_attribute(box, "aria-invalid") is None
    assert page.locator(".field.invalid").count() == 0
    assert set(panel_classes(page).values()) == {"panel"}
    assert page.input_value("#f-outer-cone_angle_deg-slider") == "45"
    assert watched.console_errors() == []


def test_a_refusal_says_the_layer_and_label_and_its_suggestion_is_one_click(watched, url):
    import httpx

    page = watched.page
    status = page.locator("#status")
    page.fill("#f-outer-cone_angle_deg", "5")                               # the juggler's outer layer
    settle(page)
    text = status.inner_text()
    assert text.startswith("Cannot fold: Outer cone angle β = 5° leaves a smaller polygon side of")
    assert not re.search(r"cone_angle|base_side|layer_height|n_sides|\bdeg\b", text)
    assert page.locator(".field.invalid").count() == 1
    assert page.locator("#group-outer .field.invalid").get_attribute("data-field") == "cone_angle_deg"
    assert "Nearest feasible: outer cone angle β ≥" in text
    page.fill("#f-outer-cone_angle_deg", "45")                              # back to the preset's value
    settle(page)
    assert status.get_attribute("class") == "status ok"
    assert page.input_value("#preset") == "juggler"
    assert "rebo pattern --preset juggler" in page.inner_text("#command")

    single_layer(page, cone_angle=5)
    expected = httpx.post(url + "api/info", json={"cone_angle_deg": 5, "base_side_mm": 20, "tuck_mm": 6}).json()
    first = float(re.match(r"cone_angle >= (\d+(?:\.\d+)?)", expected["feasible"])[1])
    button = page.locator('#status button.try[data-field="cone_angle_deg"]')
    assert button.inner_text() == f"use {first:g}"
    assert button.get_attribute("aria-label") == f"Set Cone angle β to {first:g}"
    button.click()
    settle(page)
    assert float(page.input_value("#f-shared-cone_angle_deg")) == first
    assert status.get_attribute("class") == "status ok"
    assert watched.http_errors() == {422}
    assert watched.console_errors() == []


def test_the_plots_offer_no_button_that_sends_the_design_off_this_machine(watched):
    page = watched.page
    titles = page.eval_on_selector_all(".modebar-btn", "bs => bs.map(b => b.getAttribute('data-title') || '')")
    # the modebars are there (plotly.js 2 says "png", later ones "PNG")
    assert "download plot as a png" in [t.lower() for t in titles]
    assert not [t for t in titles if re.search(r"share|cloud|chart studio", t, re.IGNORECASE)]
    for plot in ("fold3d", "curve"):
        config = page.evaluate(f"() => {{ const c = document.getElementById('{plot}')._context; "
                               "return [c.showSendToCloud, c.showEditInChartStudio]; }")
        assert config[0] is False and config[1] in (False, None)    # (plotly.js 4 has no Chart Studio key)
    # the 3D scene clips its axis titles at its box: the layout leaves room round it
    margin = page.evaluate("() => document.getElementById('fold3d')._fullLayout.margin")
    assert min(margin[side] for side in "lrtb") > 0
    assert page.evaluate("() => document.getElementById('curve')._fullLayout.yaxis.automargin") is True
    assert watched.foreign_requests() == []
    assert watched.console_errors() == []


# ------------------------------------------------------------------ the stroke under the 3D view

def motion_of(url, body: dict) -> dict:
    """What the API says of the spring's motion (the server caches it per design: fast after the page's)."""
    import httpx

    reply = httpx.post(url + "api/motion", json=body, timeout=300)
    assert reply.status_code == 200, reply.text
    return reply.json()["report"]


def plotted(page) -> list[dict]:
    """The 3D view's traces as plotted: x, y, z, intensity per layer."""
    return page.evaluate("() => document.getElementById('fold3d').data.map(t => ({name: t.name, x: [...t.x], "
                         "y: [...t.y], z: [...t.z], intensity: t.intensity ? [...t.intensity] : null}))")


def shape_at(layer: dict, stroke: float):
    import numpy as np

    return np.asarray(layer["vertices_mm"]) + stroke * np.asarray(layer["per_mm"])


def stroke_by_keys(page, presses: int) -> float:
    """Move the stroke slider with the arrow keys (each press one step) and wait for the motion to be drawn."""
    page.focus("#stroke")
    for _ in range(presses):
        page.keyboard.press("ArrowRight")
    settle(page)
    page.wait_for_function("document.querySelector('#stroke-text').dataset.force !== undefined", timeout=120000)
    return float(page.get_attribute("#stroke-text", "data-stroke"))


def test_play_runs_to_the_solid_stroke_with_the_curves_force_and_no_shape_past_the_linear_range(watched, url):
    import numpy as np

    page = watched.page
    single_layer(page)
    assert page.get_attribute("#stroke", "aria-label") == "Stroke (mm)"
    assert not [u for u in watched.requests if "/api/motion" in u]          # seconds of work: not until asked
    page.click("#stroke-play")
    assert page.inner_text("#stroke-play") == "Pause"
    page.wait_for_function("document.querySelector('#stroke-play').textContent === 'Play' && "
                           "document.querySelector('#stroke-text').dataset.force !== undefined", timeout=120000)
    designer.wait_idle(page)
    report = motion_of(url, {"preset": "specimen-35", "model": "paper"})
    solid, top = report["solid_stroke_mm"], report["shape"]["max_stroke_mm"]
    assert top < solid                                                       # so the end is past the shapes
    assert float(page.input_value("#stroke")) == pytest.approx(solid, abs=1e-9)
    assert float(page.get_attribute("#stroke-text", "data-stroke")) == pytest.approx(solid, abs=1e-9)
    curve = report["curve"]
    force = float(np.interp(solid, curve["stroke_mm"], curve["force_N"]))   # (the curve runs a little past solid)
    assert float(page.get_attribute("#stroke-text", "data-force")) == pytest.approx(force, rel=1e-9)
    text = page.inner_text("#stroke-text")
    assert f"Stroke {solid:.1f} mm: force {force:.0f} N" in text and curve["model"] in text
    note = page.inner_text("#shape-note")
    assert note.startswith(f"Shape past {top:.1f} mm not computed (linear field of the shell model: rotations reach")
    assert f"the force is the {curve['model']}'s curve" in note
    assert "past-max" in page.get_attribute("#fold3d", "class")
    caption = page.inner_text("#shape-caption")
    assert report["shape"]["source"] in caption and report["shape"]["validation"] in caption
    z = plotted(page)[0]["z"]                                                # held at the end of the shapes' range
    assert max(z) == pytest.approx(shape_at(report["layers"][0], top)[:, 2].max(), abs=1e-9)
    assert len([u for u in watched.requests if "/api/motion" in u]) == 1
    assert watched.console_errors() == []


def test_the_stroke_slider_moves_the_plotted_shape_by_the_linear_field(watched, url):
    page = watched.page
    single_layer(page)
    rest = plotted(page)[0]
    stroke = stroke_by_keys(page, 25)                                      # the keyboard: 25 steps of 0.1 mm
    assert stroke == pytest.approx(2.5, abs=1e-9)
    assert page.inner_text("#stroke-value") == "2.5 mm"
    report = motion_of(url, {"preset": "specimen-35", "model": "paper"})
    assert stroke < report["shape"]["max_stroke_mm"]
    (layer,) = plotted(page)
    assert max(layer["z"]) == pytest.approx(max(rest["z"]) - stroke, abs=0.01)
    assert max(layer["z"]) == pytest.approx(report["rest_length_mm"] - stroke, abs=0.01)
    expected = shape_at(report["layers"][0], stroke)
    assert layer["x"] == pytest.approx(list(expected[:, 0]), abs=1e-9)
    assert layer["z"] == pytest.approx(list(expected[:, 2]), abs=1e-9)
    assert page.is_hidden("#shape-note") and "past-max" not in page.get_attribute("#fold3d", "class")
    assert "paper fitted law" in page.inner_text("#stroke-text")
    assert watched.console_errors() == []


def test_the_energy_colours_are_the_density_times_the_stroke_squared(watched, url):
    page = watched.page
    single_layer(page)
    page.select_option("#fold-colour", "energy")                          # this too asks for the motion
    settle(page)
    page.wait_for_function("document.querySelector('#stroke-text').dataset.force !== undefined", timeout=120000)
    assert page.inner_text("#energy-note").startswith("No strain at rest")
    assert plotted(page)[0]["intensity"] is None                           # no uniform colour at rest
    stroke = stroke_by_keys(page, 30)
    report = motion_of(url, {"preset": "specimen-35", "model": "paper"})
    (layer,) = plotted(page)
    expected = [e * stroke**2 for e in report["layers"][0]["energy_density"]]
    assert layer["intensity"] == pytest.approx(expected, rel=1e-6)
    title = page.evaluate("() => document.getElementById('fold3d')._fullData[0].colorbar.title.text")
    assert title == "mJ/mm²"
    assert page.eval_on_selector_all("#fold3d .cbtitle text", "ts => ts.map(t => t.textContent)") == ["mJ/mm²"]
    assert "not validated" in page.inner_text("#energy-note")
    assert watched.console_errors() == []


def test_the_glb_of_this_stroke_is_the_apis_file(watched, url, tmp_path):
    import httpx

    page = watched.page
    single_layer(page)
    stroke = stroke_by_keys(page, 15)
    with page.expect_download(timeout=120000) as info:
        page.click("#stroke-glb")
    assert info.value.suggested_filename == "specimen-35-stroke1.5mm.glb"
    saved = tmp_path / "stroke.glb"
    info.value.save_as(saved)
    data = saved.read_bytes()
    assert data[:4] == b"glTF"
    body = {"preset": "specimen-35", "model": "paper", "stroke_mm": stroke}
    listing = httpx.post(url + "api/motion", json=body, timeout=300).json()
    assert listing["report"]["at_stroke"]["file"] == "specimen-35-stroke1.5mm.glb"
    assert httpx.post(url + "api/motion/files/specimen-35-stroke1.5mm.glb", json=body, timeout=300).content == data
    assert watched.console_errors() == []


def test_a_stroke_in_use_follows_a_new_design_and_drops_the_older_designs_motion(watched, url):
    page = watched.page
    single_layer(page)
    bodies: list[str] = []
    page.on("request", lambda r: bodies.append(r.post_data or "") if r.url.endswith("/api/motion") else None)
    held = []
    page.route("**/api/motion", lambda route: held.append(route) if "specimen-35" in (route.request.post_data or "")
               else route.continue_())
    page.focus("#stroke")
    for _ in range(20):
        page.keyboard.press("ArrowRight")
    page.wait_for_function("document.querySelector('#stroke-control').getAttribute('aria-busy') === 'true'")
    assert held and page.inner_text("#stroke-text").endswith("computing the motion of this design (a physics "
                                                             "solve of seconds)…")
    page.fill("#f-shared-cone_angle_deg", "33")                # a new design: its motion is asked for too
    page.wait_for_function("document.querySelector('#stroke-text').dataset.force !== undefined", timeout=120000)
    held[0].continue_()                                        # the older design's answer comes last
    settle(page)
    page.unroute("**/api/motion")
    design = json.loads(bodies[-1])
    assert design["cone_angle_deg"] == 33 and "preset" not in design
    report = motion_of(url, design)
    stroke = float(page.get_attribute("#stroke-text", "data-stroke"))
    assert stroke == pytest.approx(2.0, abs=1e-9)
    (layer,) = plotted(page)
    expected = shape_at(report["layers"][0], stroke)                          # the 33° spring's, not the 35°'s
    older = shape_at(motion_of(url, {"preset": "specimen-35", "model": "paper"})["layers"][0], stroke)
    assert older.shape != expected.shape or abs(older - expected).max() > 0.1
    assert layer["x"] == pytest.approx(list(expected[:, 0]), abs=1e-9)
    assert layer["z"] == pytest.approx(list(expected[:, 2]), abs=1e-9)
    assert page.get_attribute("#stroke-control", "aria-busy") == "false"
    assert watched.console_errors() == []


# ------------------------------------------------------------------ links, files, phones and screen readers

def test_the_url_holds_the_design_and_back_and_a_reload_restore_it(watched, url):
    from urllib.parse import parse_qs

    page = watched.page
    box = "#f-shared-cone_angle_deg"
    page.select_option("#preset", "juggler-outer")
    settle(page)
    assert parse_qs(urlparse(page.url).query) == {"preset": ["juggler-outer"]}
    page.fill(box, "33")
    settle(page)
    assert parse_qs(urlparse(page.url).query) == {"preset": ["juggler-outer"], "cone_angle_deg": ["33"]}
    drawn = pattern_lines(page)
    length = page.evaluate("history.length")
    page.go_back()                                                   # the design before: the preset itself
    settle(page)
    assert page.input_value(box) == "45"
    assert page.input_value("#preset") == "juggler-outer"
    assert page.evaluate("history.length") == length                 # back added no entry of its own
    page.go_forward()
    settle(page)
    assert page.input_value(box) == "33"
    assert pattern_lines(page) == drawn
    designer.open_designer(page, page.url)                           # a reload, or the link pasted
    assert page.input_value(box) == "33" and page.input_value("#f-shared-n_layers") == "8"
    assert page.input_value("#preset") == ""
    assert pattern_lines(page) == drawn
    assert page.get_attribute("#status", "class") == "status ok"
    # a double design's layers by name
    designer.open_designer(page, url + "?preset=juggler&inner.cone_angle_deg=40&n_layers=6")
    assert page.is_checked("input[name=kind][value=double]")
    assert page.input_value("#f-inner-cone_angle_deg") == "40" and page.input_value("#f-outer-cone_angle_deg") == "45"
    assert page.input_value("#f-shared-n_layers") == "6"
    # a value the box cannot hold is marked, not replaced by the preset's
    designer.open_designer(page, url + "?preset=juggler-outer&cone_angle_deg=abc")
    assert page.input_value(box) == ""
    assert page.get_attribute(box, "aria-invalid") == "true"
    assert page.get_attribute("#status", "class") == "status bad"
    assert page.inner_text("#status") == ('Cone angle β (the link says "abc") needs a number; nothing is sent until it '
                                          "has one.")
    assert "cone_angle_deg=abc" in page.url
    assert watched.console_errors() == []


def test_a_spec_or_a_fold_file_from_disk_sets_the_fields(watched, tmp_path):
    from rebo_fold import jobs
    from rebo_fold.pattern.spec import ReboSpec

    page = watched.page
    spec = tmp_path / "mine.toml"
    spec.write_text("cone_angle = 33\nn_layers = 6\n")
    page.set_input_files("#open-file", str(spec))
    settle(page)
    assert page.is_checked("input[name=kind][value=single]")
    assert page.input_value("#f-shared-cone_angle_deg") == "33" and page.input_value("#f-shared-n_layers") == "6"
    assert page.input_value("#preset") == ""
    assert page.get_attribute("#status", "class") == "status ok"
    assert "cone_angle_deg=33" in page.url
    data = jobs.pattern(ReboSpec(cone_angle=37), formats=["fold"]).files[0].data
    fold = tmp_path / "written.fold"
    fold.write_bytes(data if isinstance(data, bytes) else data.encode())
    page.set_input_files("#open-file", str(fold))
    settle(page)
    assert page.input_value("#f-shared-cone_angle_deg") == "37" and page.input_value("#f-shared-n_layers") == "8"
    assert page.get_attribute("#status", "class") == "status ok"
    stranger = tmp_path / "stranger.fold"
    stranger.write_text(json.dumps({"file_spec": 1.1, "vertices_coords": [[0, 0], [1, 0]], "edges_vertices": [[0, 1]]}))
    page.set_input_files("#open-file", str(stranger))
    page.wait_for_function("document.querySelector('#status').className === 'status bad'")
    assert page.inner_text("#status").startswith("Cannot open stranger.fold: stranger.fold has no rebo:spec, so it was "
                                                 "not written by rebo_fold")
    assert page.input_value("#f-shared-cone_angle_deg") == "37"                   # the design on show stays
    assert watched.http_errors() == {422}
    assert watched.console_errors() == []


def on_screen(box, viewport) -> bool:
    return (box is not None and box["width"] > 0 and box["height"] > 0 and box["x"] < viewport["width"]
            and box["x"] + box["width"] > 0 and box["y"] < viewport["height"] and box["y"] + box["height"] > 0)


def test_on_a_phone_the_field_the_status_and_the_pattern_are_in_sight_together(watched):
    page = watched.page
    viewport = {"width": 390, "height": 844}
    page.set_viewport_size(viewport)
    try:
        box = page.locator("#f-outer-cone_angle_deg")
        box.scroll_into_view_if_needed()
        box.focus()
        page.wait_for_timeout(100)
        assert page.evaluate("document.activeElement.id") == "f-outer-cone_angle_deg"
        svg = page.locator("#patterns svg").first
        for el in (box, page.locator("#status"), svg):
            assert on_screen(el.bounding_box(), viewport), el
        # the field is not under the strip
        field, strip = box.bounding_box(), page.locator("#preview").bounding_box()
        assert field["y"] + field["height"] <= strip["y"] + 1
        # the pattern fills the width rather than shrinking both layers side by side
        mm = float(re.match(r"[\d.]+", svg.get_attribute("width"))[0])
        assert svg.bounding_box()["width"] / mm > 1.5
        page.fill("#f-outer-cone_angle_deg", "5")                  # an edit: its answer is in sight
        settle(page)
        assert on_screen(page.locator("#status").bounding_box(), viewport)
        assert page.inner_text("#status").startswith("Cannot fold: Outer cone angle β = 5°")
    finally:
        page.set_viewport_size(designer.VIEWPORT)
    assert watched.http_errors() == {422}
    assert watched.console_errors() == []


def test_every_control_has_its_own_name_and_the_plots_are_described_and_keyboard_driven(watched):
    page = watched.page
    names = page.eval_on_selector_all("input, select", """els => els.map(el => el.getAttribute('aria-label') ||
        (el.labels && el.labels[0] ? el.labels[0].textContent.replace(/\\s+/g, ' ').trim() : ''))""")
    assert "" not in names
    assert len(names) == len(set(names)), [n for n in names if names.count(n) > 1]
    assert page.get_attribute("#f-outer-cone_angle_deg", "aria-label") == "Outer cone angle β (°)"
    assert page.get_attribute("#f-inner-cone_angle_deg", "aria-label") == "Inner cone angle β (°)"
    assert page.get_attribute("#f-inner-cone_angle_deg-slider", "aria-label") == "Inner cone angle β slider (°)"
    assert page.get_attribute("#busy", "role") == "status" and page.get_attribute("#busy", "aria-live") == "polite"
    for plot, summary in (("#fold3d", "#fold3d-summary"), ("#curve", "#curve-summary")):
        assert page.get_attribute(plot, "aria-describedby") == summary[1:]
    k = stiffness_of(page)
    assert f"stiffness {k:.1f} N/m" in page.text_content("#curve-summary")
    fold = page.text_content("#fold3d-summary")
    assert "rest length 80.0 mm" in fold and "outer and inner layers" in fold
    eye = "() => ({...document.getElementById('fold3d')._fullLayout.scene.camera.eye})"
    before = page.evaluate(eye)
    page.focus("#fold3d")
    page.keyboard.press("ArrowLeft")
    page.wait_for_timeout(100)
    turned = page.evaluate(eye)
    assert turned != pytest.approx(before)
    assert (turned["x"] ** 2 + turned["y"] ** 2) == pytest.approx(before["x"] ** 2 + before["y"] ** 2)
    page.keyboard.press("+")
    page.wait_for_timeout(100)
    closer = page.evaluate(eye)
    assert sum(v * v for v in closer.values()) < sum(v * v for v in turned.values())
    assert watched.console_errors() == []


def test_the_svg_for_origami_simulator_is_the_apis_simulator_svg(watched, url, tmp_path):
    import httpx

    page = watched.page
    button = page.get_by_role("button", name="SVG for Origami Simulator", exact=True)
    with page.expect_download() as info:
        button.click()
    saved = tmp_path / "sim.svg"
    info.value.save_as(saved)
    body = {"preset": "juggler", "formats": ["svg"], "profile": "simulator"}
    listing = httpx.post(url + "api/pattern", json=body, timeout=120).json()
    names = [f["path"] for f in listing["files"] if f["path"].endswith(".svg")]
    assert info.value.suggested_filename in [n.split("/")[-1] for n in names]
    first = next(n for n in names if n.split("/")[-1] == info.value.suggested_filename)
    assert httpx.post(url + f"api/pattern/files/{first}", json=body, timeout=120).content == saved.read_bytes()
    designer.wait_idle(page)
    assert watched.console_errors() == []


def test_a_full_queue_is_shown_as_busy_with_its_retry_time(browser):
    """A server whose heavy lane is full answers the physics solve with 503: the page says busy, not failed."""
    from rebo_fold.server import create_app

    app = create_app(lane_slots={"heavy": (1, 0)})
    with serve_in_background(app) as base:
        page = browser.new_page()
        watched = Watched(page, base)
        designer.open_designer(page, base)
        single_layer(page)
        app.state.lanes["heavy"].running = 1                    # as if a build held the one slot
        physics = page.locator('#stiffness [data-model="physics"]')
        physics.locator("[data-solve]").click()
        page.wait_for_timeout(50)
        designer.wait_idle(page)
        said = physics.inner_text()
        assert "The server is busy and did not make this model: server: the heavy queue is full (1 running, " \
               "0 waiting); try again in" in said, said
        assert "failed" not in said
        app.state.lanes["heavy"].running = 0
        assert watched.http_errors() == {503}
        assert watched.console_errors() == []
        page.close()

"""Headless Debian Chromium through Selenium, one fresh profile per browser, for the study pages.

Each `Browser` is a new person: its own temporary --user-data-dir (so its own localStorage),
nothing fetched from the network but the service under test (no component updates, sync,
QUIC or background requests). Selenium is pointed at Debian's chromedriver, so it downloads
no driver of its own.
"""

from __future__ import annotations

import os
import shutil
import tempfile
from pathlib import Path
from typing import Self

from selenium import webdriver
from selenium.common.exceptions import StaleElementReferenceException
from selenium.webdriver.chrome.options import Options
from selenium.webdriver.chrome.service import Service
from selenium.webdriver.common.by import By
from selenium.webdriver.remote.webelement import WebElement
from selenium.webdriver.support import expected_conditions
from selenium.webdriver.support.ui import WebDriverWait

CHROMIUM = ("/usr/bin/chromium", "/usr/bin/chromium-browser")
CHROMEDRIVER = ("/usr/bin/chromedriver", "/usr/lib/chromium/chromedriver")
FLAGS = ("--headless=new", "--no-sandbox", "--disable-gpu", "--disable-quic", "--no-first-run",
         "--disable-background-networking", "--disable-component-update", "--disable-sync",
         "--disable-dev-shm-usage", "--disable-default-apps", "--disable-extensions", "--hide-scrollbars")


def installed() -> tuple[str, str] | None:
    browser = next((p for p in CHROMIUM if os.access(p, os.X_OK)), None)
    driver = next((p for p in CHROMEDRIVER if os.access(p, os.X_OK)), None)
    return (browser, driver) if browser and driver else None


class Browser:
    def __init__(self, width: int = 1000, height: int = 1000) -> None:
        paths = installed()
        if paths is None:
            raise RuntimeError("Chromium and chromedriver are not installed (apt-get install chromium chromium-driver)")
        self.profile = Path(tempfile.mkdtemp(prefix="facestim-chromium-"))
        self.downloads = self.profile / "downloads"
        self.downloads.mkdir()
        options = Options()
        options.binary_location = paths[0]
        for flag in (*FLAGS, f"--user-data-dir={self.profile / 'profile'}", f"--window-size={width},{height}"):
            options.add_argument(flag)
        options.add_experimental_option("prefs", {"download.default_directory": str(self.downloads),
                                                  "download.prompt_for_download": False})
        os.environ.setdefault("SE_OFFLINE", "true")  # Selenium Manager: look nothing up
        self.driver = webdriver.Chrome(service=Service(executable_path=paths[1]), options=options)

    def __enter__(self) -> Self:
        return self

    def __exit__(self, *exc: object) -> None:
        self.close()

    def close(self) -> None:
        try:
            self.driver.quit()
        finally:
            shutil.rmtree(self.profile, ignore_errors=True)

    def open(self, url: str) -> None:
        self.driver.get(url)

    def wait(self, condition, timeout: float = 30):
        # The pages redraw whole views: an element found a moment ago may be gone, which is no failure.
        return WebDriverWait(self.driver, timeout, ignored_exceptions=(StaleElementReferenceException,)).until(condition)

    def find(self, css: str, timeout: float = 30) -> WebElement:
        return self.wait(expected_conditions.presence_of_element_located((By.CSS_SELECTOR, css)), timeout)

    def click(self, css: str, timeout: float = 30) -> None:
        """Clicks the element once it can be clicked; a page that redraws it meanwhile is waited for."""
        for attempt in range(3):
            try:
                self.wait(expected_conditions.element_to_be_clickable((By.CSS_SELECTOR, css)), timeout).click()
                return
            except StaleElementReferenceException:
                if attempt == 2:
                    raise

    def text(self, css: str) -> str | None:
        """The element's text read in one step (None while there is no such element)."""
        return self.js("const e = document.querySelector(arguments[0]); return e && e.textContent", css)

    def js(self, script: str, *args: object):
        return self.driver.execute_script(script, *args)

    def attribute(self, css: str, name: str) -> str | None:
        """An attribute read in one step, so a page that re-renders cannot make it stale."""
        return self.js("const e = document.querySelector(arguments[0]); return e && e.getAttribute(arguments[1])",
                       css, name)

    def heading(self) -> str:
        return self.js("const h = document.querySelector('h1'); return h ? h.textContent : ''")

    def resource_urls(self) -> list[str]:
        """Every URL the page has fetched (the Resource Timing entries)."""
        return self.driver.execute_script(
            "return performance.getEntriesByType('resource').map(e => e.name)")

    def phone(self, width: int = 390, height: int = 844) -> None:
        """Emulate a phone's screen (touch, device pixel ratio 2) for the pages loaded from now on."""
        self.driver.execute_cdp_cmd("Emulation.setDeviceMetricsOverride", {
            "width": width, "height": height, "deviceScaleFactor": 2, "mobile": True})

    def axe(self) -> list[dict]:
        """axe-core's serious or critical violations on the page as it is now."""
        from tests.browser import AXE

        if not self.js("return typeof window.axe !== 'undefined'"):
            self.js(AXE.read_text(encoding="utf-8"))
        violations = self.driver.execute_async_script(
            "const done = arguments[arguments.length - 1];"
            "axe.run(document, {resultTypes: ['violations']}).then(r => done(r.violations),"
            " e => done([{id: 'axe-error', impact: 'critical', description: String(e), nodes: []}]));")
        return [{"id": v["id"], "description": v["description"], "nodes": [n.get("target") for n in v["nodes"]][:5]}
                for v in violations if v.get("impact") in ("serious", "critical")]

    def screenshot(self, path: Path, full_height: bool = False) -> None:
        if full_height:
            height = self.driver.execute_script("return document.documentElement.scrollHeight")
            width = self.driver.execute_script("return window.innerWidth")
            self.driver.set_window_size(width, height + 120)
        self.driver.save_screenshot(str(path))

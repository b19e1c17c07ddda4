"""A headless Chromium for the tests that open premo's HTML pages (Selenium).

The browser is the system's (Debian's ``chromium`` and ``chromium-driver`` packages, which
``.ci/run`` installs): nothing is downloaded at test time. ``PREMO_CHROMIUM`` and
``PREMO_CHROMEDRIVER`` name other executables. Where none is found the tests skip, saying
so; CI fails on any skip, so there they always run.
"""

from __future__ import annotations

import os
import shutil
from collections.abc import Iterator
from typing import Any

import pytest

CHROMIUM_NAMES = ("chromium", "chromium-browser", "google-chrome")
DRIVER_NAMES = ("chromedriver", "chromium-driver")


def _find(variable: str, names: tuple[str, ...]) -> str | None:
    given = os.environ.get(variable)
    if given:
        return given if os.access(given, os.X_OK) else None
    return next((path for name in names if (path := shutil.which(name))), None)


def chromium() -> Iterator[Any]:
    """Yield a Selenium driver of a headless Chromium, or skip with the reason."""
    webdriver = pytest.importorskip("selenium.webdriver", reason="selenium is not installed")
    from selenium.webdriver.chrome.options import Options
    from selenium.webdriver.chrome.service import Service

    binary = _find("PREMO_CHROMIUM", CHROMIUM_NAMES)
    driver = _find("PREMO_CHROMEDRIVER", DRIVER_NAMES)
    if binary is None or driver is None:
        pytest.skip(
            "no Chromium found (install Debian's chromium and chromium-driver, or set "
            "PREMO_CHROMIUM and PREMO_CHROMEDRIVER)"
        )
    options = Options()
    options.binary_location = binary
    # root in a container has no user namespace for Chromium's sandbox
    for flag in ("--headless=new", "--no-sandbox", "--disable-gpu", "--window-size=1300,1800"):
        options.add_argument(flag)
    options.set_capability("goog:loggingPrefs", {"browser": "ALL"})
    browser = webdriver.Chrome(service=Service(driver), options=options)
    try:
        yield browser
    finally:
        browser.quit()

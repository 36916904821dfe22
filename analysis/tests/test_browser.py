"""The report opens in a real browser (headless Debian chromium): every figure loads, no console error."""

import pytest

import browser
from report_reader import read_html

pytestmark = pytest.mark.skipif(not browser.available(),
                                reason=f"{browser.CHROMIUM} is missing: install Debian's chromium "
                                       "(apt-get install chromium, or VFE_WITH_BROWSER=1 bash scripts/setup.sh)")


def test_string_report_renders(string_report):
    # one run covers the categorical and the per-point figures; each run also proves, with a deliberately missing
    # control image, that the probe sees a figure that fails to load
    _, out = string_report
    browser.assert_renders_cleanly(out / "index.html", len(read_html(out / "index.html").images))

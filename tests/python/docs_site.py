#!/usr/bin/env python3
"""The documentation site builds and renders: `scripts/docs` (mkdocs --strict) into a fresh
folder, then headless Chromium (Debian chromium, chromium-driver, python3-selenium) opens the
index and the first guide page from the built files and checks each renders: the title, the
navigation with the guide's pages, and on the guide page its figure loaded (naturalWidth > 0).
The screenshots are kept in PERILUNE_SCREENSHOT_DIR (ctest: the build folder's docs-site/).
Run: ctest -R docs_site (pytest)"""
import os
import subprocess
import tempfile

root = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))


def browser():
    from selenium import webdriver
    from selenium.webdriver.chrome.service import Service
    options = webdriver.ChromeOptions()
    options.binary_location = "/usr/bin/chromium"
    for flag in ("--headless=new", "--no-sandbox", "--disable-gpu", "--disable-dev-shm-usage", "--window-size=1280,1600"):
        options.add_argument(flag)
    return webdriver.Chrome(service=Service("/usr/bin/chromedriver"), options=options)


def test_site_builds_strict_and_renders():
    shots = os.environ.get("PERILUNE_SCREENSHOT_DIR") or tempfile.mkdtemp(prefix="perilune-site-")
    os.makedirs(shots, exist_ok=True)
    with tempfile.TemporaryDirectory() as site:
        r = subprocess.run([os.path.join(root, "scripts", "docs"), site], capture_output=True, text=True)
        assert r.returncode == 0, "scripts/docs failed:\n" + r.stdout[-2000:] + r.stderr[-3000:]
        from selenium.webdriver.common.by import By
        driver = browser()
        try:
            for page, image in (("index.html", False), ("guide/first-campaign.html", True)):
                driver.get("file://" + os.path.join(site, page))
                assert "Perilune" in driver.title, (page, driver.title)
                links = [a.get_attribute("textContent").strip() for a in driver.find_elements(By.CSS_SELECTOR, "nav.md-nav a.md-nav__link")]
                for wanted in ("A first campaign", "Campaign keys", "Validation"):
                    assert wanted in links, (page, wanted, links[:40])
                if image:
                    images = driver.find_elements(By.CSS_SELECTOR, "article img")
                    assert images, page + ": no figure"
                    loaded = driver.execute_script("return Array.from(document.querySelectorAll('article img')).map(i => i.complete && i.naturalWidth)")
                    assert all(loaded), (page, loaded)
                path = os.path.join(shots, page.replace("/", "_").replace(".html", ".png"))
                driver.save_screenshot(path)
                print(f"{page}: title {driver.title!r}, {len(links)} navigation links, screenshot {path}")
        finally:
            driver.quit()

"""The built site opened from disk, as the README says (file://, no server), in headless Chromium: the
search finds pages, the equations are rendered by the vendored KaTeX, the figures are embedded.

Chromium is Debian's package (`.ci/run` installs it where it may); without it the test is skipped
with that reason."""

import re
import shutil
import subprocess
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]
CHROMIUM = shutil.which("chromium") or shutil.which("chromium-browser")
# the flags of a headless run on a machine with no network (nothing is fetched: the site is offline)
FLAGS = ["--headless", "--no-sandbox", "--disable-gpu", "--disable-quic", "--no-first-run",
         "--disable-background-networking", "--disable-component-update", "--disable-sync",
         "--virtual-time-budget=8000"]

pytestmark = [pytest.mark.slow,
              pytest.mark.skipif(CHROMIUM is None, reason="no chromium (Debian package chromium) to open the site")]


@pytest.fixture(scope="module")
def site(tmp_path_factory):
    out = tmp_path_factory.mktemp("site")
    mkdocs = Path(sys.executable).with_name("mkdocs")
    proc = subprocess.run([str(mkdocs), "build", "--strict", "--site-dir", str(out)], cwd=ROOT,
                          capture_output=True, text=True, timeout=300)
    assert proc.returncode == 0, proc.stderr[-3000:]
    return out


def browse(url: str, profile: Path, *extra: str) -> str:
    proc = subprocess.run([CHROMIUM, *FLAGS, f"--user-data-dir={profile}", *extra, url], capture_output=True,
                          text=True, timeout=120)
    assert proc.returncode == 0, proc.stderr[-2000:]
    return proc.stdout


def test_the_search_finds_pages_from_disk(site, tmp_path):
    dom = browse(f"{(site / 'index.html').as_uri()}?q=Keller", tmp_path, "--dump-dom")
    assert 'md-search__input' in dom
    found = re.search(r'md-search-result__meta">(\d+) matching document', dom)
    assert found and int(found.group(1)) >= 1, "the search returned nothing from file://"


def test_the_equations_are_rendered_and_the_figures_embedded(site, tmp_path):
    model = browse((site / "model.html").as_uri(), tmp_path, "--dump-dom")
    assert model.count('class="katex-display"') >= 5 and "\\begin{aligned}" not in re.sub(
        r'<annotation[^>]*>.*?</annotation>', "", model, flags=re.S)  # every display equation typeset
    page = site / "results" / "physics.html"
    images = re.findall(r'<img[^>]+src="([^"]+\.png)"', browse(page.as_uri(), tmp_path, "--dump-dom"))
    assert len(images) == 2 and all((page.parent / src).resolve().is_file() for src in images)
    shot = tmp_path / "model.png"
    browse((site / "model.html").as_uri(), tmp_path, "--window-size=1280,2400", f"--screenshot={shot}")
    assert shot.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n" and shot.stat().st_size > 50_000

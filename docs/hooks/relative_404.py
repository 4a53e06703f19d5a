"""mkdocs hook: the 404 page with relative links, so that it opens from the file system as every other page does.

mkdocs renders 404.html with site-root links (``/assets/...``), which resolve only under a web server; the site is
meant to open from disk (``use_directory_urls: false``, the offline plugin). The 404 page lies at the site's root,
so ``./`` is the root.
"""

import re
from pathlib import Path


def on_post_build(config, **kwargs):
    page = Path(config["site_dir"]) / "404.html"
    if page.is_file():
        page.write_text(re.sub(r'(href|src)="/(?!/)', r'\1="./', page.read_text()))

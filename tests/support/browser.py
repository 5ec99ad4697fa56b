"""A real browser for the tests: Debian's chromium driven by Playwright, kept offline.

Playwright never downloads a browser here (``playwright install`` is never run): it
starts /usr/bin/chromium with the flags every test browser gets (renderers.CHROMIUM_FLAGS).
A page is opened with ``visit``, which records what a user's browser would show in its
console and every request the page makes besides loading itself, and aborts those
requests, so a test can assert that a page works from ``file://`` with nothing fetched.
"""

from __future__ import annotations

import contextlib
from collections.abc import Iterator
from dataclasses import dataclass, field
from pathlib import Path

from renderers import CHROMIUM, CHROMIUM_FLAGS


@contextlib.contextmanager
def chromium_browser() -> Iterator:
    """A headless chromium (a playwright Browser), closed at the end."""
    from playwright.sync_api import sync_playwright  # only the browser tests pay for it

    with sync_playwright() as playwright:
        browser = playwright.chromium.launch(executable_path=CHROMIUM, args=CHROMIUM_FLAGS, headless=True)
        try:
            yield browser
        finally:
            browser.close()


@dataclass
class Visit:
    """A page opened from a file, and what it did."""

    page: object  # playwright Page
    url: str
    #: console messages of type "error" and uncaught exceptions, as a user's console shows them
    console_errors: list[str] = field(default_factory=list)
    #: every URL the page asked for besides itself (each was aborted)
    requests: list[str] = field(default_factory=list)


@contextlib.contextmanager
def visit(browser, path: Path, viewport: tuple[int, int] = (1280, 900)) -> Iterator[Visit]:
    """Open ``path`` in a fresh context (no shared cache or storage), wait for it to load."""
    context = browser.new_context(viewport={"width": viewport[0], "height": viewport[1]})
    try:
        page = context.new_page()
        seen = Visit(page=page, url=path.resolve().as_uri())

        def asked(request) -> None:
            if request.url != seen.url:
                seen.requests.append(request.url)

        # every request, file: and data: ones too, is seen here; route aborts what goes out
        page.on("request", asked)
        context.route("**/*", lambda route: route.continue_() if route.request.url == seen.url else route.abort())
        page.on("console", lambda message: message.type == "error" and seen.console_errors.append(message.text))
        page.on("pageerror", lambda error: seen.console_errors.append(f"uncaught: {error}"))
        page.goto(seen.url, wait_until="load")
        yield seen
    finally:
        context.close()

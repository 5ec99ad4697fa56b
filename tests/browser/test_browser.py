"""The browser the HTML tests use: Debian's chromium under Playwright, offline.

These prove the harness itself: a page made here runs its script from ``file://``, and
``visit`` sees every console error and every request a page makes, and lets none out.
"""

from __future__ import annotations

from pathlib import Path

from browser import visit


def page(folder: Path, body: str) -> Path:
    path = folder / "page.html"
    path.write_text(f"<!DOCTYPE html><html><body>{body}</body></html>", encoding="utf-8")
    return path


def test_a_self_contained_page_runs_from_a_file_with_nothing_fetched(chromium, tmp_path):
    clickable = page(
        tmp_path,
        "<style>#out { color: green }</style>"
        "<svg width='40' height='40'><circle id='dot' cx='20' cy='20' r='10'/></svg><p id='out'>not run</p>"
        "<script>dot.addEventListener('click', () => { out.textContent = 'clicked'; });</script>",
    )
    with visit(chromium, clickable) as seen:
        seen.page.click("#dot")
        assert seen.page.inner_text("#out") == "clicked"
        assert seen.console_errors == []
        assert seen.requests == []


def test_console_errors_and_requests_are_seen_and_nothing_leaves(chromium, tmp_path):
    # .invalid never resolves; the route aborts these requests before any lookup anyway
    leaky = page(
        tmp_path,
        "<img src='https://images.example.invalid/a.png'><p id='out'>waiting</p>"
        "<script>console.error('boom'); fetch('https://api.example.invalid/data')"
        ".then(() => { out.textContent = 'fetched'; }, () => { out.textContent = 'refused'; });</script>",
    )
    with visit(chromium, leaky) as seen:
        seen.page.wait_for_function("out.textContent !== 'waiting'")
        assert seen.page.inner_text("#out") == "refused"
        assert "boom" in seen.console_errors
        assert sorted(seen.requests) == ["https://api.example.invalid/data", "https://images.example.invalid/a.png"]

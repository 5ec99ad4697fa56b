"""Eviction (CacheFolder.evict): least recently used first, precompiled headers before
any facts, a header with its entry."""

from __future__ import annotations

import os

from sclint.analyzer.cache import CacheFolder


def _plant(folder, key: str, suffix: str, size: int, mtime: int) -> None:
    path = folder / key[:2] / f"{key}{suffix}"
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_bytes(b"x" * size)
    os.utime(path, ns=(mtime, mtime))


def _left(folder) -> set[str]:
    return {path.name for path in folder.glob("*/*")}


def test_headers_go_before_facts_older_or_not_and_each_with_its_entry(tmp_path):
    old_facts, header, new_facts = "a" * 64, "b" * 64, "c" * 64
    _plant(tmp_path, old_facts, ".json", 100, 1_000)
    _plant(tmp_path, header, ".json", 10, 3_000)
    _plant(tmp_path, header, ".pch", 1_000, 3_000)
    _plant(tmp_path, new_facts, ".json", 100, 2_000)
    CacheFolder(tmp_path, limit=300).evict()
    assert _left(tmp_path) == {f"{old_facts}.json", f"{new_facts}.json"}


def test_among_facts_the_least_recently_used_go_first(tmp_path):
    keys = ["d" * 64, "e" * 64, "f" * 64]
    for age, key in enumerate(keys):
        _plant(tmp_path, key, ".json", 100, 1_000 + age)
    CacheFolder(tmp_path, limit=200).evict()
    assert _left(tmp_path) == {f"{keys[1]}.json", f"{keys[2]}.json"}


def test_a_folder_under_its_limit_keeps_its_headers(tmp_path):
    header = "0" * 64
    _plant(tmp_path, header, ".json", 10, 1_000)
    _plant(tmp_path, header, ".pch", 1_000, 1_000)
    CacheFolder(tmp_path, limit=2_000).evict()
    assert _left(tmp_path) == {f"{header}.json", f"{header}.pch"}

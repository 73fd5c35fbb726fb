"""One numba cache folder per state of the kernel sources (bogie_cli.numba_cache).

numba checks a cached function against its own file only; the folder key must cover every file
compiled code depends on, or an edit of a callee's file alone would run stale compiled code.
"""

from __future__ import annotations

import ast
import os
import re
import shutil
import subprocess
import sys
import textwrap
from pathlib import Path

from bogie_cli import numba_cache

PACKAGE = Path(numba_cache.__file__).resolve().parent
DECORATOR = re.compile(r"\b(njit|jit|vectorize|guvectorize|cfunc)\b")


def _module_path(name: str) -> Path | None:
    relative = Path(*name.split(".")[1:])
    for candidate in (PACKAGE / relative.with_suffix(".py"), PACKAGE / relative / "__init__.py"):
        if candidate.is_file():
            return candidate
    return None


def _imports(path: Path) -> set[Path]:
    found: set[Path] = set()
    for node in ast.walk(ast.parse(path.read_text())):
        names: list[str] = []
        if isinstance(node, ast.ImportFrom) and node.module and node.level == 0:
            if node.module.split(".")[0] == "bogie_cli":
                names.append(node.module)
                names.extend(f"{node.module}.{alias.name}" for alias in node.names)
        elif isinstance(node, ast.Import):
            names.extend(a.name for a in node.names if a.name.split(".")[0] == "bogie_cli")
        for name in names:
            target = _module_path(name)
            if target is not None:
                found.add(target)
    return found


def _compiled_modules() -> set[Path]:
    modules = set()
    for path in PACKAGE.rglob("*.py"):
        tree = ast.parse(path.read_text())
        for node in ast.walk(tree):
            if isinstance(node, (ast.FunctionDef, ast.AsyncFunctionDef)):
                if any(DECORATOR.search(ast.unparse(d)) for d in node.decorator_list):
                    modules.add(path)
                    break
    return modules


def test_key_covers_every_module_compiled_code_depends_on():
    closure: set[Path] = set()
    todo = list(_compiled_modules())
    assert PACKAGE / "engine" / "kernels.py" in todo
    while todo:
        path = todo.pop()
        if path in closure:
            continue
        closure.add(path)
        todo.extend(_imports(path) - closure)
    closure.discard(PACKAGE / "__init__.py")  # the version string only
    listed = set(numba_cache._source_files())
    missing = sorted(str(p.relative_to(PACKAGE)) for p in closure - listed)
    assert not missing, f"add to numba_cache.KERNEL_SOURCES: {missing}"


def test_key_follows_every_listed_file(tmp_path, monkeypatch):
    copy = tmp_path / "bogie_cli"
    for path in numba_cache._source_files():
        target = copy / path.relative_to(PACKAGE)
        target.parent.mkdir(parents=True, exist_ok=True)
        shutil.copy2(path, target)
    monkeypatch.setattr(numba_cache, "PACKAGE", copy)
    before = numba_cache.cache_key()
    assert numba_cache.cache_key() == before  # deterministic
    callee = copy / "control" / "dampers.py"
    stat = callee.stat()
    os.utime(callee, ns=(stat.st_atime_ns, stat.st_mtime_ns + 1_000_000_000))
    after = numba_cache.cache_key()
    assert after != before
    os.utime(callee, ns=(stat.st_atime_ns, stat.st_mtime_ns))
    assert numba_cache.cache_key() == before
    (copy / "vehicle" / "codes.py").write_text("# edited\n")
    assert numba_cache.cache_key() != before


def test_processes_select_the_same_folder_and_children_keep_it(tmp_path):
    script = textwrap.dedent("""
        import os, subprocess, sys
        import numba.core.config as config
        import bogie_cli
        print(os.environ["NUMBA_CACHE_DIR"])
        print(config.CACHE_DIR)
        child = subprocess.run([sys.executable, "-c",
                                "import os, bogie_cli; print(os.environ['NUMBA_CACHE_DIR'])"],
                               capture_output=True, text=True, check=True)
        print(child.stdout.strip())
    """)
    env = {**os.environ, "NUMBA_CACHE_DIR": str(tmp_path / "cache")}
    result = subprocess.run([sys.executable, "-c", script], capture_output=True, text=True,
                            env=env, check=True, timeout=120)
    own, configured, child = result.stdout.split()
    expected = str(tmp_path / "cache" / f"src-{numba_cache.cache_key()}")
    assert own == configured == child == expected


def test_stale_folders_are_the_other_source_states(tmp_path, monkeypatch):
    current = tmp_path / "src-0123456789abcdef"
    other = tmp_path / "src-fedcba9876543210"
    unrelated = tmp_path / "engine_1234"
    for folder in (current, other, unrelated):
        folder.mkdir()
    monkeypatch.setenv("NUMBA_CACHE_DIR", str(current))
    assert numba_cache.stale_folders() == [other]

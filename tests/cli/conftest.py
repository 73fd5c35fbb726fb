"""Helpers for end-to-end command tests."""

from __future__ import annotations

import subprocess
import sys
from pathlib import Path

import pytest

REPO = Path(__file__).resolve().parents[2]
SCENARIOS = REPO / "scenarios"


@pytest.fixture
def bogie(capsys):
    """Run ``bogie ARGS`` in-process through the real entry point; return (code, stdout, stderr)."""
    from bogie_cli.cli.main import run

    def invoke(*args: str) -> tuple[int, str, str]:
        try:
            run([str(a) for a in args])
            code = 0
        except SystemExit as stop:
            code = stop.code if isinstance(stop.code, int) else (0 if stop.code is None else 1)
        captured = capsys.readouterr()
        return code, captured.out, captured.err

    return invoke


def run_subprocess(*args: str, cwd: Path | None = None) -> subprocess.CompletedProcess:
    """Run ``bogie`` as a separate process (to see exit codes and stderr exactly as a user)."""
    return subprocess.run([sys.executable, "-m", "bogie_cli.cli.main", *map(str, args)],
                          capture_output=True, text=True, cwd=cwd, timeout=600)

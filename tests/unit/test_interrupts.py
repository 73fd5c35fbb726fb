"""SIGTERM inside a finaliser still ends the command cleanly (bogie_cli.interrupts).

CI once caught a SIGTERM whose handler ran inside a weakref callback of the garbage collector
during an HDF5 write: Python printed "Exception ignored in ..." with a traceback and the command
carried on. The script below provokes exactly that (the signal raised inside ``__del__``) and
checks that the exception still unwinds the block in ordinary code, once, without a traceback.
"""

from __future__ import annotations

import subprocess
import sys
import textwrap

SCRIPT = textwrap.dedent("""
    import signal, time
    from bogie_cli.interrupts import Terminated, cleanup_on_signals

    class SignalInFinaliser:
        def __del__(self):
            signal.raise_signal(signal.SIGTERM)
            for _ in range(1000):
                pass

    try:
        with cleanup_on_signals():
            SignalInFinaliser()
            for _ in range(2000):
                time.sleep(0.001)
            print("block ran to its end", flush=True)
    except Terminated:
        print("unwound by Terminated", flush=True)
        raise
""")


def test_sigterm_inside_a_finaliser_still_terminates_without_traceback():
    result = subprocess.run([sys.executable, "-c", SCRIPT], capture_output=True, text=True,
                            timeout=60)
    assert result.returncode == 143, (result.stdout, result.stderr)
    assert result.stdout.strip() == "unwound by Terminated"
    assert "Traceback" not in result.stderr and "Exception ignored" not in result.stderr
    assert result.stderr.count("bogie: terminated by SIGTERM") == 1


def test_other_unraisable_exceptions_still_reported():
    script = textwrap.dedent("""
        from bogie_cli.interrupts import cleanup_on_signals

        class Faulty:
            def __del__(self):
                raise RuntimeError("a finaliser's own error")

        with cleanup_on_signals():
            Faulty()
    """)
    result = subprocess.run([sys.executable, "-c", script], capture_output=True, text=True,
                            timeout=60)
    assert result.returncode == 0
    assert "a finaliser's own error" in result.stderr


def test_each_block_announces_its_own_termination():
    # An in-process caller (a test, a notebook) may run several commands: the second SIGTERM,
    # in a later block, is announced too (the flag only suppresses re-deliveries of one signal).
    script = textwrap.dedent("""
        import signal
        from bogie_cli.interrupts import Terminated, cleanup_on_signals

        for _ in range(2):
            try:
                with cleanup_on_signals():
                    signal.raise_signal(signal.SIGTERM)
            except Terminated:
                pass
    """)
    result = subprocess.run([sys.executable, "-c", script], capture_output=True, text=True,
                            timeout=60)
    assert result.returncode == 0, result.stderr
    assert result.stderr.count("bogie: terminated by SIGTERM") == 2

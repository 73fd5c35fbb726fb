"""bogie: railway vehicle (bogie) dynamics design studies.

SI units everywhere inside the package; see ``docs/CONVENTIONS.md``.
"""

from bogie_cli.numba_cache import select_cache_folder as _select_cache_folder

__version__ = "0.1.0"

# Before any kernel module is imported: numba's cache folder follows the state of every source
# compiled code depends on (numba itself checks a function's own file only).
_select_cache_folder()

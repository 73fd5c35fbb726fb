"""bogie: railway vehicle (bogie) dynamics design studies.

SI units everywhere inside the package; see ``docs/CONVENTIONS.md``.
"""

__version__ = "0.1.0"

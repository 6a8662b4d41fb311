"""colcon's ament_python build of this package (``setup()``: ament_python_setup.setup_package).

The package directory is the Python package itself, so every top-level package shares one
``setup()``, at the repository root (ament_python_setup.py); colcon runs this file from here.
"""

from __future__ import annotations

import sys
from pathlib import Path

PACKAGE_DIR = Path(__file__).resolve().parent


def main() -> None:
    """Run ``setup()`` for the package in this directory."""
    sys.path.insert(0, str(PACKAGE_DIR.parent))
    from ament_python_setup import setup_package

    setup_package(PACKAGE_DIR)


if __name__ == "__main__":
    main()

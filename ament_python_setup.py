"""``setup()`` of the ament_python packages that colcon builds from this repository.

Each top-level package directory (``sim_node/``, ``bags/``, ...) is at once the Python package
and the ROS package: next to the modules it holds ``package.xml``, ``setup.py`` (which calls
`setup_package`), ``setup.cfg`` and the ament marker ``resource/<package>``. `setup_package`
maps the Python package from the parent directory (``package_dir={"": ".."}``, the way the
top-level ``pyproject.toml`` sees it) and takes the rest from the two files that already
describe the package, so the pip install and the colcon build cannot drift apart:

- from ``package.xml``: name, version, description, maintainer, license;
- from ``pyproject.toml``: the console scripts (the ``[project.scripts]`` entries whose module
  lies in this package; ``setup.cfg``'s ``[install] install_scripts`` puts them into
  ``lib/<package>/`` for ``ros2 run``) and the package-data globs (URDFs, YAML, ``py.typed``).

Data files: the marker into ``share/ament_index/resource_index/packages/``, ``package.xml``
into ``share/<package>/``, the data files of the package (``robot_model/urdf/*.urdf``,
``nutshell/scenarios/*.yaml``, ...) into ``share/<package>/<their directory>/`` and
``launch/*.launch.py`` into ``share/<package>/launch/`` (``ros2 launch <package> <file>``).

There is no ``develop`` command (`NoDevelopDistribution`): for ``colcon build
--symlink-install`` colcon first links every first-level package into the build directory as
``<build>/<package_dir>/<package>`` (``colcon_core.task.python.build._symlinks_in_build``);
for a package directory that holds its own setup.py that path is ``<build>/../<package>``, the
build directory itself: colcon deletes it, then fails to link (FileNotFoundError). Without
``develop`` in ``setup.py --help-commands`` colcon installs the package as ``colcon build``
does (a copy: rebuild after editing the sources).
"""

from __future__ import annotations

import xml.etree.ElementTree as ElementTree
from importlib import metadata
from pathlib import Path
from typing import Any

import tomllib
from setuptools import find_namespace_packages, setup  # type: ignore[import-untyped]
from setuptools.dist import Distribution  # type: ignore[import-untyped]
from setuptools.errors import ModuleError  # type: ignore[import-untyped]

SHARE_EXCLUDED = {"package.xml", "py.typed"}  # package data that share/<package>/ does not get
MARKER_DIRECTORY = "resource"  # resource/<package>: the ament index marker
LAUNCH_DIRECTORY = "launch"  # launch/*.launch.py -> share/<package>/launch/


class NoDevelopDistribution(Distribution):  # type: ignore[misc]  # setuptools: untyped
    """A Distribution without the ``develop`` command (see the module docstring)."""

    def print_commands(self) -> None:
        """``setup.py --help-commands`` (what colcon reads) lists every command but develop."""
        for entry_point in metadata.entry_points(group="distutils.commands"):
            if entry_point.name != "develop" and entry_point.name not in self.cmdclass:
                self.cmdclass[entry_point.name] = entry_point.load()
        super(Distribution, self).print_commands()  # distutils' listing of self.cmdclass

    def get_command_class(self, command: str) -> Any:
        if command == "develop":
            raise ModuleError(
                "this package has no develop command: its directory is the Python package "
                "(see ament_python_setup.py); install it (colcon build) instead"
            )
        return super().get_command_class(command)


def manifest(package_dir: Path) -> dict[str, str]:
    """Name, version, description, maintainer (+ email) and license from ``package.xml``."""
    root = ElementTree.parse(package_dir / "package.xml").getroot()
    maintainer = root.find("maintainer")
    if maintainer is None:
        raise ValueError(f"{package_dir / 'package.xml'}: no <maintainer>")
    fields = {tag: (root.findtext(tag) or "").strip() for tag in ("name", "version", "license")}
    fields["description"] = " ".join((root.findtext("description") or "").split())
    fields["maintainer"] = (maintainer.text or "").strip()
    fields["maintainer_email"] = maintainer.get("email", "")
    return fields


def console_scripts(package: str, pyproject: dict[str, Any]) -> list[str]:
    """The ``[project.scripts]`` entries whose module lies in ``package``, as ``name = target``."""
    scripts: dict[str, str] = pyproject["project"].get("scripts", {})
    return [
        f"{name} = {target}"
        for name, target in sorted(scripts.items())
        if target.split(":")[0].split(".")[0] == package
    ]


def package_data_globs(pyproject: dict[str, Any]) -> tuple[list[str], list[str]]:
    """The top-level package-data globs: (included, excluded) (key ``*`` of
    ``[tool.setuptools.package-data]`` and ``[tool.setuptools.exclude-package-data]``)."""
    tables = pyproject["tool"]["setuptools"]
    included: list[str] = tables["package-data"]["*"]
    excluded: list[str] = tables.get("exclude-package-data", {}).get("*", [])
    return included, excluded


def share_data_files(package_dir: Path, globs: list[str]) -> list[tuple[str, list[str]]]:
    """``(share/<package>/<dir>, [files])`` for the package data in the package's directories."""
    package = package_dir.name
    by_directory: dict[str, list[str]] = {}
    for pattern in globs:
        for path in sorted(package_dir.rglob(pattern)):
            relative = path.relative_to(package_dir)
            if path.name in SHARE_EXCLUDED:
                continue
            target = "/".join(("share", package, *relative.parent.parts))
            by_directory.setdefault(target, []).append(relative.as_posix())
    return sorted(by_directory.items())


def data_files(package_dir: Path, globs: list[str]) -> list[tuple[str, list[str]]]:
    """Every data file of the colcon install (see the module docstring), relative to setup.py."""
    package = package_dir.name
    files = [
        ("share/ament_index/resource_index/packages", [f"{MARKER_DIRECTORY}/{package}"]),
        (f"share/{package}", ["package.xml"]),
    ]
    files += share_data_files(package_dir, globs)
    launch_files = sorted((package_dir / LAUNCH_DIRECTORY).glob("*.launch.py"))
    if launch_files:
        files.append(
            (
                f"share/{package}/{LAUNCH_DIRECTORY}",
                [f"{LAUNCH_DIRECTORY}/{path.name}" for path in launch_files],
            )
        )
    return files


def setup_package(package_dir: Path) -> None:
    """``setup()`` of the package in ``package_dir`` (run from that directory, as colcon does)."""
    package = package_dir.name
    fields = manifest(package_dir)
    if fields["name"] != package:
        raise ValueError(
            f"{package_dir / 'package.xml'}: <name> {fields['name']!r} is not the directory "
            f"name {package!r}"
        )
    with open(package_dir.parent / "pyproject.toml", "rb") as file:
        pyproject = tomllib.load(file)
    globs, excluded = package_data_globs(pyproject)
    setup(
        distclass=NoDevelopDistribution,
        name=package,
        version=fields["version"],
        description=fields["description"],
        maintainer=fields["maintainer"],
        maintainer_email=fields["maintainer_email"],
        license=fields["license"],
        package_dir={"": ".."},
        packages=find_namespace_packages(
            "..",
            include=[package, f"{package}.*"],
            exclude=[f"{package}.{MARKER_DIRECTORY}", "*.__pycache__"],
        ),
        package_data={"": globs},
        exclude_package_data={"": excluded},
        data_files=data_files(package_dir, globs),
        entry_points={"console_scripts": console_scripts(package, pyproject)},
        zip_safe=False,
    )

"""The ROS 2 packages colcon builds from the repository (ROS-free: read as colcon reads them).

Every top-level package has a format-3 ament_python ``package.xml`` naming its directory at the
pyproject version, exec dependencies that cover (and only cover) what its code imports, the
ament marker, and a ``setup.py`` whose configuration - captured the way colcon captures it, in a
fresh interpreter - installs the pyproject console scripts of the package into
``lib/<package>/`` and its data into ``share/<package>/``.
"""

from __future__ import annotations

import ast
import configparser
import importlib.util
import json
import re
import subprocess
import sys
import textwrap
import xml.etree.ElementTree as ElementTree
from pathlib import Path
from typing import Any

import pytest
import tomllib

from ros_runtime.msg import SHORT_NAMES

REPO = Path(__file__).resolve().parents[2]
PYPROJECT = tomllib.loads((REPO / "pyproject.toml").read_text())
PACKAGES = [p.rstrip("*") for p in PYPROJECT["tool"]["setuptools"]["packages"]["find"]["include"]]
VERSION = PYPROJECT["project"]["version"]

# Python modules -> their rosdep keys (rosdistro rosdep/python.yaml; pinocchio and eigenpy are
# packages of the Jazzy distribution). Optional imports (ruckig, mujoco, pyarrow) have none.
ROSDEP_KEYS = {
    "numpy": "python3-numpy",
    "yaml": "python3-yaml",
    "matplotlib": "python3-matplotlib",
    "pinocchio": "pinocchio",
    "eigenpy": "eigenpy",
    "rosbags": "python3-rosbags-pip",
}
PIP_ONLY = {"cyclonedds", "lz4", "zstandard"}  # no rosdep key: named in a package.xml comment
ROS_PYTHON = {  # ROS 2 Python packages a package may import directly
    "rclpy", "rcl_interfaces", "launch", "launch_ros", "rosidl_runtime_py", "rosbag2_py",
    "ament_index_python",
}  # fmt: skip
LAUNCH_CLI = "ros2launch"  # what `ros2 launch` needs, for a package that ships launch files


def manifest(package: str) -> ElementTree.Element:
    return ElementTree.parse(REPO / package / "package.xml").getroot()


def exec_depends(package: str) -> set[str]:
    return {(e.text or "").strip() for e in manifest(package).findall("exec_depend")}


def sources(package: str) -> list[Path]:
    """The package's modules (not its setup.py), shipped launch files included."""
    directory = REPO / package
    return [p for p in directory.rglob("*.py") if p.relative_to(directory) != Path("setup.py")]


def _ros_package(type_name: str) -> str:
    return type_name.split("/")[0]


def imported_dependencies(package: str) -> set[str]:
    """The dependencies the package's code imports, as package.xml names them.

    Our packages by name; ROS message packages for the names imported from ``ros_runtime.msg``
    and the ``pkg/msg/Name`` literals passed to its ``get`` (under any alias); ROS Python
    packages imported directly; rosdep keys of the Python modules in ROSDEP_KEYS. ros_runtime's
    own ``msg`` module imports every SHORT_NAMES package on the rclpy backend.
    """
    found: set[str] = set()
    if package == "ros_runtime":
        found |= {_ros_package(t) for t in SHORT_NAMES.values()}
    for path in sources(package):
        tree = ast.parse(path.read_text(encoding="utf-8"))
        getters = set()
        for node in ast.walk(tree):
            modules: list[str] = []
            if isinstance(node, ast.Import):
                modules = [alias.name for alias in node.names]
            elif isinstance(node, ast.ImportFrom) and node.level == 0 and node.module:
                modules = [node.module]
                if node.module == "ros_runtime.msg":
                    for alias in node.names:
                        if alias.name in SHORT_NAMES:
                            found.add(_ros_package(SHORT_NAMES[alias.name]))
                        elif alias.name == "get":
                            getters.add(alias.asname or alias.name)
            for module in modules:
                top = module.split(".")[0]
                ours = top in PACKAGES and top != package
                if ours or top in ROS_PYTHON or top.endswith("_msgs"):
                    found.add(top)
                elif top in ROSDEP_KEYS:
                    found.add(ROSDEP_KEYS[top])
        for node in ast.walk(tree):
            if (
                isinstance(node, ast.Call)
                and isinstance(node.func, ast.Name)
                and node.func.id in getters
                and node.args
                and isinstance(node.args[0], ast.Constant)
            ):
                found.add(_ros_package(str(node.args[0].value)))
    if list((REPO / package / "launch").glob("*.launch.py")):
        found.add(LAUNCH_CLI)
    return found


def pip_only_imports(package: str) -> set[str]:
    found = set()
    for path in sources(package):
        for node in ast.walk(ast.parse(path.read_text(encoding="utf-8"))):
            if isinstance(node, ast.Import):
                found |= {a.name.split(".")[0] for a in node.names}
            elif isinstance(node, ast.ImportFrom) and node.level == 0 and node.module:
                found.add(node.module.split(".")[0])
    return found & PIP_ONLY


@pytest.mark.parametrize("package", PACKAGES)
def test_manifest_is_an_ament_python_package_of_this_directory(package: str) -> None:
    root = manifest(package)
    assert root.tag == "package" and root.get("format") == "3"
    assert root.findtext("name") == package
    assert root.findtext("version") == VERSION
    assert root.findtext("export/build_type") == "ament_python"
    assert root.findtext("license") == PYPROJECT["project"]["license"]
    maintainer = root.find("maintainer")
    assert maintainer is not None and "@" in maintainer.get("email", "")
    assert (root.findtext("description") or "").strip()
    marker = REPO / package / "resource" / package
    assert marker.is_file() and marker.read_bytes() == b""


@pytest.mark.parametrize("package", PACKAGES)
def test_exec_depends_are_what_the_code_imports(package: str) -> None:
    assert exec_depends(package) == imported_dependencies(package)
    text = (REPO / package / "package.xml").read_text()
    comments = " ".join(re.findall(r"<!--(.*?)-->", text, re.S))
    for module in pip_only_imports(package):
        assert re.search(rf"pip only.*\b{module}\b", comments), f"{package}: {module} not named"


def test_the_dependency_scan_sees_imports() -> None:
    """The scan itself: message packages of ros_runtime.msg names and get() literals."""
    assert {"sensor_msgs", "rosgraph_msgs", "tf2_msgs", "robot_model"} <= imported_dependencies(
        "sim_node"
    )
    assert "std_msgs" in imported_dependencies("ik_node")  # message_type("std_msgs/msg/...")
    assert {"launch", "launch_ros", LAUNCH_CLI} <= imported_dependencies("nutshell")
    assert {"rclpy", "rcl_interfaces"} <= imported_dependencies("ros_runtime")


@pytest.mark.parametrize("package", PACKAGES)
def test_setup_cfg_puts_console_scripts_where_ros2_run_looks(package: str) -> None:
    config = configparser.ConfigParser()
    config.read(REPO / package / "setup.cfg")
    assert config.get("install", "install_scripts") == f"$base/lib/{package}"
    assert not config.has_section("develop")  # no develop command (ament_python_setup)


# colcon's capture of setup() (colcon_python_setup_py: run_setup(..., stop_after='config') in a
# fresh interpreter, in the package directory), and of `setup.py --help-commands`
CAPTURE = textwrap.dedent(
    """
    import contextlib, io, json, os, sys
    from distutils.core import run_setup
    out = {}
    for package in sys.argv[1:]:
        os.chdir(os.path.join(REPO, package))
        dist = run_setup('setup.py', script_args=('--dry-run',), stop_after='config')
        listing = io.StringIO()
        with contextlib.redirect_stdout(listing):
            run_setup('setup.py', script_args=('--help-commands',), stop_after='commandline')
        out[package] = {
            'version': dist.metadata.version,
            'package_dir': dist.package_dir,
            'packages': dist.packages,
            'package_data': dist.package_data,
            'exclude_package_data': dist.exclude_package_data,
            'data_files': dist.data_files,
            'console_scripts': dist.entry_points['console_scripts'],
            'commands': listing.getvalue(),
        }
    print(json.dumps(out))
    """
)


@pytest.fixture(scope="module")
def setup_configs() -> dict[str, Any]:
    if importlib.util.find_spec("setuptools") is None:
        pytest.skip("setuptools is not installed in this interpreter (colcon builds need it)")
    code = f"REPO = {str(REPO)!r}\n" + CAPTURE
    result = subprocess.run(
        [sys.executable, "-c", code, *PACKAGES],
        capture_output=True,
        text=True,
        timeout=120,
        check=True,
    )
    configs: dict[str, Any] = json.loads(result.stdout.splitlines()[-1])
    return configs


def listed_commands(help_text: str) -> set[str]:
    """What colcon reads from ``setup.py --help-commands`` (colcon_core PythonBuildTask)."""
    return {
        line.split()[0] for line in help_text.splitlines() if line.startswith("  ") and line.strip()
    }


@pytest.mark.parametrize("package", PACKAGES)
def test_setup_py_installs_the_pyproject_scripts_and_data(
    package: str, setup_configs: dict[str, Any]
) -> None:
    config = setup_configs[package]
    assert config["version"] == VERSION
    scripts = {
        name: target
        for name, target in PYPROJECT["project"]["scripts"].items()
        if target.split(".")[0] == package
    }
    assert sorted(config["console_scripts"]) == sorted(f"{n} = {t}" for n, t in scripts.items())
    # the package directory is the Python package: mapped from the parent directory
    assert config["package_dir"] == {"": ".."}
    expected = sorted(
        ".".join(p.parent.relative_to(REPO).parts)
        for p in (REPO / package).rglob("__init__.py")
    )
    assert sorted(
        p for p in config["packages"] if (REPO / p.replace(".", "/") / "__init__.py").exists()
    ) == expected
    assert all(not p.endswith(".resource") for p in config["packages"])
    globs = PYPROJECT["tool"]["setuptools"]["package-data"]["*"]
    assert config["package_data"] == {"": globs}
    assert config["exclude_package_data"] == {"": ["package.xml"]}
    data = {target: sorted(files) for target, files in config["data_files"]}
    assert data["share/ament_index/resource_index/packages"] == [f"resource/{package}"]
    assert data[f"share/{package}"] == ["package.xml"]
    for target, files in data.items():
        for file in files:
            assert (REPO / package / file).is_file(), f"{target}: {file}"
    commands = listed_commands(config["commands"])
    # colcon --symlink-install runs `setup.py develop` only if it is listed (see
    # ament_python_setup); egg_info and install are what colcon uses instead
    assert {"egg_info", "build", "install", "install_data"} <= commands
    assert "develop" not in commands


def test_setup_py_ships_urdfs_scenarios_and_launch_files(setup_configs: dict[str, Any]) -> None:
    robot = dict((t, sorted(f)) for t, f in setup_configs["robot_model"]["data_files"])
    urdfs = sorted(f"urdf/{p.name}" for p in (REPO / "robot_model" / "urdf").glob("*.urdf"))
    assert robot["share/robot_model/urdf"] == urdfs and len(urdfs) == 4
    assert robot["share/robot_model/dh"] == ["dh/arm7.yaml", "dh/scara.yaml"]
    assert "robot_model.urdf" in setup_configs["robot_model"]["packages"]  # package data too
    shell = dict((t, sorted(f)) for t, f in setup_configs["nutshell"]["data_files"])
    scenarios = sorted(p.name for p in (REPO / "nutshell" / "scenarios").glob("*.yaml"))
    assert shell["share/nutshell/scenarios"] == [f"scenarios/{s}" for s in scenarios]
    assert shell["share/nutshell/launch"] == [
        f"launch/{Path(s).stem}.launch.py" for s in scenarios
    ]
    assert "share/sim_node/launch" not in dict(setup_configs["sim_node"]["data_files"])


def test_pyproject_discovery_leaves_the_ros_files_out() -> None:
    """The pip install maps the same packages as before: no resource/ namespace packages, and
    no package.xml in the wheel (a copy in an in-tree build/ would be a duplicate to colcon)."""
    if importlib.util.find_spec("setuptools") is None:
        pytest.skip("setuptools is not installed in this interpreter")
    from setuptools import find_namespace_packages  # type: ignore[import-untyped]

    find = PYPROJECT["tool"]["setuptools"]["packages"]["find"]
    found = find_namespace_packages(str(REPO), include=find["include"], exclude=find["exclude"])
    assert {p.split(".")[0] for p in found} == set(PACKAGES)
    assert not [p for p in found if p.split(".")[-1] == "resource"]
    assert {"robot_model.urdf", "robot_model.dh", "nutshell.scenarios"} <= set(found)
    assert PYPROJECT["tool"]["setuptools"]["exclude-package-data"]["*"] == ["package.xml"]


def test_colcon_does_not_crawl_the_committed_non_packages() -> None:
    assert (REPO / "interop" / "COLCON_IGNORE").is_file()  # the Rust peer and its target/
    # the repository root is no package of its own (colcon would stop crawling there)
    assert not (REPO / "package.xml").exists() and not (REPO / "setup.py").exists()

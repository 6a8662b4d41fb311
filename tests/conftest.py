"""Shared fixtures.

DDS stays on loopback: the environment below is set before any test module can
create a participant. A user's explicit setting (already in the environment)
is kept.
"""

from __future__ import annotations

import itertools
import os
from collections.abc import Iterator

import pytest

from nutshell.domain_lease import lease_domain_id

os.environ.setdefault("ROS_AUTOMATIC_DISCOVERY_RANGE", "LOCALHOST")


def _fix_this_process_on_the_dds_backend() -> None:
    """The test process itself always runs on the dds backend; the processes it starts run on
    ``NUTSHELL_BACKEND`` as given (``make test-ros``: rclpy). The fixtures and peers here then
    observe the nodes under test as an independent ROS 2 stack would (a mixed graph), and the
    same assertions hold on both backends."""
    children = os.environ.get("NUTSHELL_BACKEND")
    os.environ["NUTSHELL_BACKEND"] = "dds"
    import ros_runtime  # noqa: F401  (the backend is chosen once, at import)

    if children is None:
        del os.environ["NUTSHELL_BACKEND"]
    else:
        os.environ["NUTSHELL_BACKEND"] = children


_fix_this_process_on_the_dds_backend()

# Successive tests start their search at successive ids; the lease makes sure no
# other test run on this machine (another pytest, a benchmark, the demo) holds it.
_NEXT_START = itertools.count(os.getpid())


@pytest.fixture
def ros_domain_id(monkeypatch: pytest.MonkeyPatch) -> Iterator[int]:
    """A ROS_DOMAIN_ID that no other run on this machine uses, exported to the environment."""
    with lease_domain_id(next(_NEXT_START)) as domain:
        monkeypatch.setenv("ROS_DOMAIN_ID", str(domain))
        monkeypatch.setenv("ROS_AUTOMATIC_DISCOVERY_RANGE", "LOCALHOST")
        yield domain

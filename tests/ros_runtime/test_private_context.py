"""ros_runtime.private_context: a context of the active backend on a given domain."""

from __future__ import annotations

import pytest

import ros_runtime as rt
from ros_runtime.private_context import new_context, private_context


@pytest.mark.dds
def test_private_context_is_the_active_backends_on_the_domain(ros_domain_id: int) -> None:
    with private_context(domain_id=ros_domain_id) as context:
        assert isinstance(context, rt.Context)
        assert context.ok()
        assert context is not rt.get_default_context()
        node = rt.Node("private_probe", context=context)
        assert node.context is context
        node.destroy_node()
    assert not context.ok()


@pytest.mark.dds
def test_private_context_shuts_down_after_an_earlier_shutdown(ros_domain_id: int) -> None:
    with private_context(domain_id=ros_domain_id) as context:
        context.try_shutdown()  # a signal may have shut it down already
    assert not context.ok()
    again = new_context(domain_id=ros_domain_id)
    try:
        assert again.ok()
    finally:
        again.try_shutdown()

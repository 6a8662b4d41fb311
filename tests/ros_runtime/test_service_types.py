"""Service and action types (ros_runtime.interface_defs, service_types) against a real Jazzy.

Every expected value below was taken from a ROS 2 Jazzy built from source (the ``jazzy``
branches; rcl_interfaces, type_description_interfaces, action_msgs and service_msgs 2.0.2,
control_msgs 5.8.0): the hashes are the ``type_hashes`` that rosidl_generator_type_description
wrote to ``install/share/<pkg>/srv/<Name>.json`` and ``install/share/<pkg>/action/<Name>.json``
(``rcl_interfaces/srv/GetParameters.json`` ...), the bytes are rclpy's ``serialize_message``.
No ROS is needed to run these tests.
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

import pytest

from ros_runtime import cdr, interface_defs
from ros_runtime.errors import InterfaceDefinitionError, UnknownInterfaceTypeError
from ros_runtime.interface_defs import message_texts
from ros_runtime.messages import dds_type_name, message_class, message_fields, typestore
from ros_runtime.service_types import action_type, service_type
from ros_runtime.type_hash import type_description, type_hash
from tests.ros_runtime.test_cdr import rosbags_bytes

# "type_hashes" of the Jazzy install's generated .json files: for each service the service, its
# request, response and event (rcl_interfaces/srv/*.json, type_description_interfaces/srv/
# GetTypeDescription.json, action_msgs/srv/CancelGoal.json, rcl_interfaces etc. 2.0.2), and every
# control_msgs type in control_msgs/action/FollowJointTrajectory.json (control_msgs 5.8.0).
JAZZY_HASHES = {
    "rcl_interfaces/srv/DescribeParameters": (
        "RIHS01_845b484d71eb0673dae682f2e3ba3c4851a65a3dcfb97bddd82c5b57e91e4cff"
    ),
    "rcl_interfaces/srv/DescribeParameters_Request": (
        "RIHS01_05dd1c2bc87dec2627105c8070d6f9725c781a4f2ab852975bf105462b82b644"
    ),
    "rcl_interfaces/srv/DescribeParameters_Response": (
        "RIHS01_ad6747319613c6131589e062e095b469a46cc764f7d0f12a001a49e6cd893995"
    ),
    "rcl_interfaces/srv/DescribeParameters_Event": (
        "RIHS01_3deba64c035093033c690184834441551a53128ea2539f71f2596fbc4ed9de43"
    ),
    "rcl_interfaces/srv/GetLoggerLevels": (
        "RIHS01_03bf1bebd0d6514c7ed0ba7c5e08dc9f2f39c759fe99e1e30ea4157d7674f72d"
    ),
    "rcl_interfaces/srv/GetLoggerLevels_Request": (
        "RIHS01_490ace424a5f5b14cb4e1e95030d7fe366d8df0fd9fe4d03b44d6009504fd2cc"
    ),
    "rcl_interfaces/srv/GetLoggerLevels_Response": (
        "RIHS01_228685d350911d213047abe756f5bf566d2f76b359c4e9fac16e5ef652aff910"
    ),
    "rcl_interfaces/srv/GetLoggerLevels_Event": (
        "RIHS01_c835a586d832cb17c01c512f8ffd449fd5384f5bd33fb44d76329d875d1f0875"
    ),
    "rcl_interfaces/srv/GetParameterTypes": (
        "RIHS01_da199c878688b3e530bdfe3ca8f74cb9fa0c303101e980a9e8f260e25e1c80ca"
    ),
    "rcl_interfaces/srv/GetParameterTypes_Request": (
        "RIHS01_87d7ec5ef545d4daa289d500025d31fb2437bc8b8365ca367161c4dac4be33fd"
    ),
    "rcl_interfaces/srv/GetParameterTypes_Response": (
        "RIHS01_ac1335dce67c478e669434f6ac2fbff34fcd529580f272d3006785ba8b54e47f"
    ),
    "rcl_interfaces/srv/GetParameterTypes_Event": (
        "RIHS01_9516adca0cc885d46a59c2362fb8eb5f4906b046518266f8c645b454b0dddc60"
    ),
    "rcl_interfaces/srv/GetParameters": (
        "RIHS01_bf9803d5c74cf989a5de3e0c2e99444599a627c7ff75f97b8c05b01003675cbc"
    ),
    "rcl_interfaces/srv/GetParameters_Request": (
        "RIHS01_135a9e1c3d7cebef792f6687d7ddf99949b21a0bd9a320d863a9110a3f5cf4d6"
    ),
    "rcl_interfaces/srv/GetParameters_Response": (
        "RIHS01_9fa773b46e39cc5d02db6224d8fd520bb9caeeffc2b27c96c1e59431baba9f2a"
    ),
    "rcl_interfaces/srv/GetParameters_Event": (
        "RIHS01_84eeb9247b09067c35bd8750d5c8555b700e394a616737c4624f15ae02e64c4d"
    ),
    "rcl_interfaces/srv/ListParameters": (
        "RIHS01_3e6062bfbb27bfb8730d4cef2558221f51a11646d78e7bb30a1e83afac3aad9d"
    ),
    "rcl_interfaces/srv/ListParameters_Request": (
        "RIHS01_a1b0b5d6b967a5b8ac5bc8563c3ea678f349e312a6a4967227c5a96bc5ce38df"
    ),
    "rcl_interfaces/srv/ListParameters_Response": (
        "RIHS01_31b937b82de3612426be79f231e386259f97e8dc843e3f2845288b4bfa296bdd"
    ),
    "rcl_interfaces/srv/ListParameters_Event": (
        "RIHS01_89c5b5aaf68ec925ae9bbc5569ee21de82959b4d1496dbd498792ad825b9b292"
    ),
    "rcl_interfaces/srv/SetLoggerLevels": (
        "RIHS01_3ff86cb4e91fbf9abae15c234ecc874448de6ece8e193401c077cf116e4f6d78"
    ),
    "rcl_interfaces/srv/SetLoggerLevels_Request": (
        "RIHS01_4e7768e0f4c749205f35bc05449f83fad18c42de52c16b1934d66c2f68ffd862"
    ),
    "rcl_interfaces/srv/SetLoggerLevels_Response": (
        "RIHS01_ba51739027e57cb9120015737f4618579684047d862b2b16a76bc399d987d6d3"
    ),
    "rcl_interfaces/srv/SetLoggerLevels_Event": (
        "RIHS01_ce7d563c54edbff5addfea9ae8f8bcb7ba755673cdc0761064ec0d4adf18b6d9"
    ),
    "rcl_interfaces/srv/SetParameters": (
        "RIHS01_56eed9a67e169f9cb6c1f987bc88f868c14a8fc9f743a263bc734c154015d7e0"
    ),
    "rcl_interfaces/srv/SetParameters_Request": (
        "RIHS01_130d46386b7e84ea9ecf60608a4d83cbe5e5cb7c6cc5b712b7a4e3a6c254e932"
    ),
    "rcl_interfaces/srv/SetParameters_Response": (
        "RIHS01_7a0e8140a0b8d98308fa81a5403a766e610af29a239caf54b7553227906fc266"
    ),
    "rcl_interfaces/srv/SetParameters_Event": (
        "RIHS01_5060f52369bcff7f9dbd6eca21ee521859e471e71b33a8a8df26d5236fe54a80"
    ),
    "rcl_interfaces/srv/SetParametersAtomically": (
        "RIHS01_0e192ef259c07fc3c07a13191d27002222e65e00ccec653ca05e856f79285fcd"
    ),
    "rcl_interfaces/srv/SetParametersAtomically_Request": (
        "RIHS01_db0bd950ed5ed867a0e90b225e44dea382d762c0762ff3e0ee842190042a59e5"
    ),
    "rcl_interfaces/srv/SetParametersAtomically_Response": (
        "RIHS01_31b1a38c5b0b9d893ee24da45f69638f4561c78461d82d52750f429b534502b8"
    ),
    "rcl_interfaces/srv/SetParametersAtomically_Event": (
        "RIHS01_42fc0821e6e8fcff2b150cefc7d8269f0ce65139e1dc715b15267a4bcf63a189"
    ),
    "type_description_interfaces/srv/GetTypeDescription": (
        "RIHS01_69b9c19c1021405984cc60dbbb1edceb147a6538b411d812ba6afabeed962cd5"
    ),
    "type_description_interfaces/srv/GetTypeDescription_Request": (
        "RIHS01_470f56ccbcf13d55c78c8b735fb12da03e639e5acded994426c89d94778d9e28"
    ),
    "type_description_interfaces/srv/GetTypeDescription_Response": (
        "RIHS01_648c49d976240861a482f961c5621ddd0d2135d8cce6f297a76d4f6376d93b75"
    ),
    "type_description_interfaces/srv/GetTypeDescription_Event": (
        "RIHS01_491e3350e7a0b11918fb16a523cf01a22d76fdaa53c43b52164fea14aabb5612"
    ),
    "action_msgs/srv/CancelGoal": (
        "RIHS01_573d8b0a534451d7bc2ac8c5ffde8ac14b8593b7001175d0cd6516dcbeb8689a"
    ),
    "action_msgs/srv/CancelGoal_Request": (
        "RIHS01_3d3c84653c1f96918086887e1dcb236faec88b81a5b14fd4cf4840065bcdf8af"
    ),
    "action_msgs/srv/CancelGoal_Response": (
        "RIHS01_35e682cf3f510e83c70a82a4aac888496dedee56773bf9d8e5e0aa81f9e1c960"
    ),
    "action_msgs/srv/CancelGoal_Event": (
        "RIHS01_178f81615ce6be41ad328211d7a56b08b00e73f41f0b8aec256b2f3ff97a5e7e"
    ),
    "control_msgs/action/FollowJointTrajectory": (
        "RIHS01_738ebcb7a2d7cfa42f9f1001cc99ce3a4383d1cfe508015d9be8485e4b1c66f6"
    ),
    "control_msgs/action/FollowJointTrajectory_Feedback": (
        "RIHS01_3fd0aaecf71725121ae1ff7f01098a5e0da581e672be18a6b2c286cb43d96b49"
    ),
    "control_msgs/action/FollowJointTrajectory_FeedbackMessage": (
        "RIHS01_80398fcb9674a79081a9906e2ccf0c804dd7cb15e22e362e606ee87186beab71"
    ),
    "control_msgs/action/FollowJointTrajectory_GetResult": (
        "RIHS01_e3ceb38e3e1867c8dc0f46014df26e90eb93422f27e9e97f936e07f94be4bc8b"
    ),
    "control_msgs/action/FollowJointTrajectory_GetResult_Event": (
        "RIHS01_43161a489e52daaa5bbc2fa74f73f1804d099574fcf8f819170807d75472662a"
    ),
    "control_msgs/action/FollowJointTrajectory_GetResult_Request": (
        "RIHS01_ecf7ea8463d3beec7084bca75216d0b01b87b6e1e4e09679bb26093041efcbe9"
    ),
    "control_msgs/action/FollowJointTrajectory_GetResult_Response": (
        "RIHS01_08eefbaa146ce02ba45898d5e99160afd6c4c54a30d159aee0f2ca6035b1580f"
    ),
    "control_msgs/action/FollowJointTrajectory_Goal": (
        "RIHS01_8a9060704b269608f5a340934cc26e66869dd14bdac29e2e7fd9ec8b9882d205"
    ),
    "control_msgs/action/FollowJointTrajectory_Result": (
        "RIHS01_8002e99ed2c14c6faa522f2a93c26d744c5982f254f9e98ff9c6f19789bdb220"
    ),
    "control_msgs/action/FollowJointTrajectory_SendGoal": (
        "RIHS01_b13789dddc325a7a962825c45e28c77d37237ec129dd0c34dc5994562938c57f"
    ),
    "control_msgs/action/FollowJointTrajectory_SendGoal_Event": (
        "RIHS01_906dd566308db02673c73c654f69bdd84738589629c1bc2841ddb49059ed1c6f"
    ),
    "control_msgs/action/FollowJointTrajectory_SendGoal_Request": (
        "RIHS01_179c93691f1f6d1d115881ff88c3917b7cc6eac2ba4bf56766cc7c4389e19ef1"
    ),
    "control_msgs/action/FollowJointTrajectory_SendGoal_Response": (
        "RIHS01_e6a48ba740ae254500129a877f0b071be8663a115da1a539b74599cc97921fbf"
    ),
    "control_msgs/msg/JointComponentTolerance": (
        "RIHS01_739ea7566931944d33830fa10f1bf5e7a7fbdc3172bce7a7eaac642bd6e3ffa4"
    ),
    "control_msgs/msg/JointTolerance": (
        "RIHS01_c254f9cece0f3b733017b6990fd46d1326e25242d6b8844398c97d9a88e7d648"
    ),
}

RCL_INTERFACES_SERVICES = [
    "DescribeParameters",
    "GetLoggerLevels",
    "GetParameterTypes",
    "GetParameters",
    "ListParameters",
    "SetLoggerLevels",
    "SetParameters",
    "SetParametersAtomically",
]

# Jazzy's rclpy (ros2/rclpy jazzy, with the Jazzy install sourced):
#   req = GetParameters.Request(names=["kp", "robot", "use_sim_time"])
#   res = GetParameters.Response(values=[double 50.0, string "arm7", bool True, integer -7,
#         byte_array [0x01, 0xff], double_array [0.5, -1.25], string_array ["a", "bc"],
#         ParameterValue()])  (ParameterValue(type=PARAMETER_..., <kind>_value=...))
#   rclpy.serialization.serialize_message(req).hex(), serialize_message(res).hex()
RCLPY_REQUEST = bytes.fromhex(
    "0001000003000000030000006b70000006000000726f626f740000000d0000007573655f73696d5f74696d6500"
)
RCLPY_RESPONSE = bytes.fromhex(
    "0001000008000000030000000000000000000000000000000000494001000000000000000000000000000000"
    "00000000000000000000000004000000000000000000000000000000000000000500000061726d3700000000"
    "0000000000000000000000000000000000000000010100000000000000000000000000000000000000000000"
    "0100000000000000000000000000000000000000000000000000000002000000f9ffffffffffffff00000000"
    "0000000001000000000000000000000000000000000000000000000000000000050000000000000000000000"
    "000000000000000001000000000000000200000001ff00000000000000000000000000000000000008000000"
    "0000000000000000000000000000000000000000010000000000000000000000000000000000000002000000"
    "000000000000e03f000000000000f4bf00000000090000000000000000000000000000000000000001000000"
    "0000000000000000000000000000000000000000020000000200000061000000030000006263000000000000"
    "0000000000000000000000000000000001000000000000000000000000000000000000000000000000000000"
)


def _get_parameters_messages() -> tuple[Any, Any]:
    service = service_type("rcl_interfaces/srv/GetParameters")
    value = message_class("rcl_interfaces/msg/ParameterValue")
    kinds = message_class("rcl_interfaces/msg/ParameterType")
    request = service.request(names=["kp", "robot", "use_sim_time"])
    response = service.response(
        values=[
            value(type=kinds.PARAMETER_DOUBLE, double_value=50.0),
            value(type=kinds.PARAMETER_STRING, string_value="arm7"),
            value(type=kinds.PARAMETER_BOOL, bool_value=True),
            value(type=kinds.PARAMETER_INTEGER, integer_value=-7),
            value(type=kinds.PARAMETER_BYTE_ARRAY, byte_array_value=b"\x01\xff"),
            value(type=kinds.PARAMETER_DOUBLE_ARRAY, double_array_value=[0.5, -1.25]),
            value(type=kinds.PARAMETER_STRING_ARRAY, string_array_value=["a", "bc"]),
            value(),
        ]
    )
    return request, response


@pytest.mark.parametrize("type_name", sorted(JAZZY_HASHES))
def test_type_hash_equals_jazzy(type_name: str) -> None:
    assert type_hash(type_name) == JAZZY_HASHES[type_name]


def test_every_service_of_the_data_files_is_checked() -> None:
    expected = {f"rcl_interfaces/srv/{name}" for name in RCL_INTERFACES_SERVICES}
    expected |= {
        "type_description_interfaces/srv/GetTypeDescription",
        "action_msgs/srv/CancelGoal",
        "control_msgs/action/FollowJointTrajectory_SendGoal",
        "control_msgs/action/FollowJointTrajectory_GetResult",
    }
    assert set(interface_defs.services()) == expected
    assert set(interface_defs.actions()) == {"control_msgs/action/FollowJointTrajectory"}
    for name in [*expected, *interface_defs.actions()]:
        assert name in JAZZY_HASHES


def test_service_description_as_rosidl_writes_it() -> None:
    # the type_description_msg of Jazzy's rcl_interfaces/srv/GetParameters.json
    description = type_description("rcl_interfaces/srv/GetParameters")
    own = description["type_description"]
    assert own["type_name"] == "rcl_interfaces/srv/GetParameters"
    assert [
        (f["name"], f["type"]["type_id"], f["type"]["nested_type_name"]) for f in own["fields"]
    ] == [
        ("request_message", 1, "rcl_interfaces/srv/GetParameters_Request"),
        ("response_message", 1, "rcl_interfaces/srv/GetParameters_Response"),
        ("event_message", 1, "rcl_interfaces/srv/GetParameters_Event"),
    ]
    assert [t["type_name"] for t in description["referenced_type_descriptions"]] == [
        "builtin_interfaces/msg/Time",
        "rcl_interfaces/msg/ParameterValue",
        "rcl_interfaces/srv/GetParameters_Event",
        "rcl_interfaces/srv/GetParameters_Request",
        "rcl_interfaces/srv/GetParameters_Response",
        "service_msgs/msg/ServiceEventInfo",
    ]


def test_event_message_fields() -> None:
    fields = {spec.name: spec for spec in message_fields("rcl_interfaces/srv/GetParameters_Event")}
    assert list(fields) == ["info", "request", "response"]
    assert fields["info"].nested == "service_msgs/msg/ServiceEventInfo"
    assert (fields["request"].container, fields["request"].length) == ("sequence", 1)
    assert fields["response"].nested == "rcl_interfaces/srv/GetParameters_Response"


def test_service_type() -> None:
    service = service_type("rcl_interfaces/srv/GetParameters")
    assert service.request is message_class("rcl_interfaces/srv/GetParameters_Request")
    assert service.response.__msgtype__ == "rcl_interfaces/srv/GetParameters_Response"
    assert service.event.__msgtype__ == "rcl_interfaces/srv/GetParameters_Event"
    assert service.request_dds_type == "rcl_interfaces::srv::dds_::GetParameters_Request_"
    assert service.response_dds_type == "rcl_interfaces::srv::dds_::GetParameters_Response_"
    assert service.type_hash == JAZZY_HASHES["rcl_interfaces/srv/GetParameters"]
    assert service_type("rcl_interfaces/GetParameters") is service
    assert service.request().names == []


def test_action_type() -> None:
    action = action_type("control_msgs/action/FollowJointTrajectory")
    prefix = "control_msgs/action/FollowJointTrajectory"
    assert action.goal.__msgtype__ == f"{prefix}_Goal"
    assert action.feedback_message.__msgtype__ == f"{prefix}_FeedbackMessage"
    assert action.send_goal.request.__msgtype__ == f"{prefix}_SendGoal_Request"
    assert action.get_result.response.__msgtype__ == f"{prefix}_GetResult_Response"
    assert action.type_hash == JAZZY_HASHES[prefix]
    assert action.send_goal.type_hash == JAZZY_HASHES[f"{prefix}_SendGoal"]
    assert action.send_goal.request_dds_type == (
        "control_msgs::action::dds_::FollowJointTrajectory_SendGoal_Request_"
    )
    assert dds_type_name(f"{prefix}_FeedbackMessage") == (
        "control_msgs::action::dds_::FollowJointTrajectory_FeedbackMessage_"
    )
    assert action.result.INVALID_JOINTS == -2
    assert message_class("control_msgs/msg/JointComponentTolerance").ROTATION == 5
    assert action_type("control_msgs/FollowJointTrajectory") is action
    request = action.send_goal.request()
    assert request.goal.trajectory.joint_names == [] and len(request.goal_id.uuid) == 16


def test_default_value_of_the_srv_file() -> None:
    # GetTypeDescription.srv: "bool include_type_sources true" (rosbags drops the default)
    request = message_class("type_description_interfaces/srv/GetTypeDescription_Request")()
    assert request.include_type_sources is True


def test_unknown_service_type_is_refused() -> None:
    with pytest.raises(UnknownInterfaceTypeError, match="'rcl_interfaces/srv/Nope'"):
        service_type("rcl_interfaces/srv/Nope")
    with pytest.raises(
        UnknownInterfaceTypeError, match="'control_msgs/action/FollowJointTrajectory'"
    ):
        service_type("control_msgs/action/FollowJointTrajectory")


def test_unknown_action_type_is_refused() -> None:
    with pytest.raises(UnknownInterfaceTypeError, match="'control_msgs/action/GripperCommand'"):
        action_type("control_msgs/action/GripperCommand")


def test_malformed_definition_is_refused(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    bad = tmp_path / "pkg" / "srv" / "Bad.srv"
    bad.parent.mkdir(parents=True)
    bad.write_text("string a\n")
    monkeypatch.setattr(interface_defs, "INTERFACE_DIR", tmp_path)
    with pytest.raises(
        InterfaceDefinitionError, match=r"Bad\.srv: 0 '---' separators, a \.srv has 1"
    ):
        message_texts()


@pytest.mark.parametrize("which", ["request", "response"])
def test_get_parameters_cdr_equals_rclpy_and_rosbags(which: str) -> None:
    request, response = _get_parameters_messages()
    msg, rclpy_bytes = (
        (request, RCLPY_REQUEST) if which == "request" else (response, RCLPY_RESPONSE)
    )
    data = cdr.encode(msg)
    assert data == rclpy_bytes
    assert data == rosbags_bytes(msg)
    decoded = cdr.decode(type(msg), rclpy_bytes)
    assert decoded == msg
    assert cdr.encode(decoded) == rclpy_bytes
    theirs = typestore().deserialize_cdr(rclpy_bytes, msg.__msgtype__)
    assert bytes(typestore().serialize_cdr(theirs, msg.__msgtype__)) == rclpy_bytes


def test_data_files_ship_as_package_data() -> None:
    """The .srv/.action/.msg files are in packages setuptools finds, matched by its globs."""
    import tomllib

    # a Python 3.12 venv has no setuptools (the 3.11 run checks this)
    setuptools = pytest.importorskip("setuptools", reason="setuptools is not installed")
    find_namespace_packages = setuptools.find_namespace_packages

    repo = Path(__file__).resolve().parents[2]
    pyproject = tomllib.loads((repo / "pyproject.toml").read_text(encoding="utf-8"))
    find = pyproject["tool"]["setuptools"]["packages"]["find"]
    found = set(
        find_namespace_packages(str(repo), include=find["include"], exclude=find["exclude"])
    )
    globs = pyproject["tool"]["setuptools"]["package-data"]["*"]
    files = sorted(p for p in interface_defs.INTERFACE_DIR.rglob("*") if p.is_file())
    assert len(files) == 13
    for path in files:
        assert ".".join(path.parent.relative_to(repo).parts) in found, path
        assert any(path.match(glob) for glob in globs), path

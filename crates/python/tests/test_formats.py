"""log.ulg and log.mcap read by the field's own readers (issue 25): pyulog
(PX4's) for ULog, the `mcap` package (Foxglove's) for MCAP, the JSON Schema
validator for each message, and Foxglove's published protobuf schemas for the
well-known ones."""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pytest

import quatcopter
from conftest import read_csv, run_cli

pyulog = pytest.importorskip("pyulog")
mcap_reader = pytest.importorskip("mcap.reader")
jsonschema = pytest.importorskip("jsonschema")

# PX4-Autopilot's msg definitions (their .msg order; constants left out).
PX4_MSGS = {
    "vehicle_local_position": """uint64 timestamp;uint64 timestamp_sample;bool xy_valid;bool z_valid;
bool v_xy_valid;bool v_z_valid;float32 x;float32 y;float32 z;float32[2] delta_xy;uint8 xy_reset_counter;
float32 delta_z;uint8 z_reset_counter;float32 vx;float32 vy;float32 vz;float32 z_deriv;float32[2] delta_vxy;
uint8 vxy_reset_counter;float32 delta_vz;uint8 vz_reset_counter;float32 ax;float32 ay;float32 az;
float32 heading;float32 heading_var;float32 unaided_heading;float32 delta_heading;uint8 heading_reset_counter;
bool heading_good_for_control;float32 tilt_var;bool xy_global;bool z_global;uint64 ref_timestamp;
float64 ref_lat;float64 ref_lon;float32 ref_alt;bool dist_bottom_valid;float32 dist_bottom;
float32 dist_bottom_var;float32 delta_dist_bottom;uint8 dist_bottom_reset_counter;
uint8 dist_bottom_sensor_bitfield;float32 eph;float32 epv;float32 evh;float32 evv;bool dead_reckoning;
float32 vxy_max;float32 vz_max;float32 hagl_min;float32 hagl_max_z;float32 hagl_max_xy""",
    "vehicle_attitude": """uint64 timestamp;uint64 timestamp_sample;float32[4] q;float32[4] delta_q_reset;
uint8 quat_reset_counter""",
    "vehicle_angular_velocity": """uint64 timestamp;uint64 timestamp_sample;float32[3] xyz;
float32[3] xyz_derivative""",
    "actuator_motors": """uint64 timestamp;uint64 timestamp_sample;uint16 reversible_flags;
float32[12] control""",
    "sensor_combined": """uint64 timestamp;float32[3] gyro_rad;uint32 gyro_integral_dt;
int32 accelerometer_timestamp_relative;float32[3] accelerometer_m_s2;uint32 accelerometer_integral_dt;
uint8 accelerometer_clipping;uint8 gyro_clipping;uint8 accel_calibration_count;uint8 gyro_calibration_count""",
    "vehicle_local_position_setpoint": """uint64 timestamp;float32 x;float32 y;float32 z;float32 yaw;
float32 yawspeed;float32 vx;float32 vy;float32 vz;float32[3] acceleration;float32[3] jerk;float32[3] thrust""",
    "battery_status": """uint64 timestamp;uint8 id;bool connected;float32 voltage_v;float32 current_a;
float32 current_average_a;float32 discharged_mah;float32 remaining;float32 scale;float32 time_remaining_s;
float32 temperature;uint8 priority;uint16 interface_error;float32[14] voltage_cell_v;
float32 max_cell_voltage_delta;bool is_powering_off;bool is_required;uint8 warning;uint16 faults;
float32 ocv_estimate;float32 ocv_estimate_filtered;float32 volt_based_soc_estimate;float32 voltage_prediction;
float32 prediction_error;float32 estimation_covariance_norm;uint8 cell_count;uint8 source;uint16 capacity;
uint16 cycle_count;uint16 average_time_to_empty;char[32] serial_number;uint16 manufacture_date;
uint16 state_of_health;uint16 max_error;float32 design_capacity_wh;float32 full_charge_capacity_wh;
float32 remaining_capacity_wh;uint16 over_discharge_count;float32 nominal_voltage;
float32 internal_resistance_estimate""",
    "vehicle_status": """uint64 timestamp;uint64 armed_time;uint64 takeoff_time;uint8 arming_state;
uint8 latest_arming_reason;uint8 latest_disarming_reason;uint64 nav_state_timestamp;
uint8 nav_state_user_intention;uint8 nav_state;uint8 executor_in_charge;uint32 valid_nav_states_mask;
uint32 can_set_nav_states_mask;uint16 failure_detector_status;uint8 hil_state;uint8 vehicle_type;
bool failsafe;bool failsafe_and_user_took_over;uint8 failsafe_defer_state;bool gcs_connection_lost;
uint8 gcs_connection_lost_counter;bool high_latency_data_link_lost;bool is_vtol;bool is_vtol_tailsitter;
bool in_transition_mode;bool in_transition_to_fw;uint8 system_type;uint8 system_id;uint8 component_id;
bool safety_button_available;bool safety_off;bool power_input_valid;bool usb_connected;
bool open_drone_id_system_present;bool open_drone_id_system_healthy;bool parachute_system_present;
bool parachute_system_healthy;bool avoidance_system_required;bool avoidance_system_valid;
bool rc_calibration_in_progress;bool calibration_enabled;bool pre_flight_checks_pass""",
}
C_TYPES = {"float32": "float", "float64": "double", "bool": "bool", "char": "char"}
SIZES = {"int8": 1, "uint8": 1, "bool": 1, "char": 1, "int16": 2, "uint16": 2, "int32": 4,
         "uint32": 4, "float32": 4, "int64": 8, "uint64": 8, "float64": 8}


def px4_fields(topic: str):
    """The (type, name) fields pyulog reports for a PX4 topic: PX4's uORB
    generator sorts the .msg fields by element size, largest first
    (stably), and arrays are one field per element, `name[i]`."""
    fields = []
    for f in PX4_MSGS[topic].replace("\n", "").split(";"):
        ty, name = f.split()
        base, _, n = ty.partition("[")
        fields.append((base, name, int(n[:-1]) if n else None))
    fields.sort(key=lambda f: -SIZES[f[0]])
    out = []
    for base, name, n in fields:
        c = C_TYPES.get(base, base + "_t")
        if n is None:
            out.append((name, c))
        else:
            out.extend((f"{name}[{i}]", c) for i in range(n))
    return out


@pytest.fixture(scope="module")
def runs(tmp_path_factory):
    """The noisy turbulent circle (sensors, wind) and the loop (an attitude
    schedule: no desired position for a while), 5 s each, with every format,
    flown through Python and the log kept."""
    base = tmp_path_factory.mktemp("formats")
    out = {}
    for name, seconds in [("paper-circle-turbulence-noisy", 5.0), ("paper-loop", 30.0)]:
        s = quatcopter.load(name)
        s.set("sim.duration", seconds)
        result = quatcopter.run(s)
        folder = result.write(base / name, formats=["ulog", "mcap"])
        out[name] = (result, Path(folder))
    return out


def ulog_of(folder: Path):
    return pyulog.ULog(str(folder / "log.ulg"))


def topic(ulog, name, multi_id=0):
    (d,) = [d for d in ulog.data_list if d.name == name and d.multi_id == multi_id]
    return d


def test_pyulog_reads_every_file_with_px4s_topics_fields_and_types(runs):
    for name, (_, folder) in runs.items():
        u = ulog_of(folder)
        names = {d.name for d in u.data_list}
        expect = set(PX4_MSGS) | {
            "vehicle_local_position_groundtruth", "vehicle_attitude_groundtruth",
            "vehicle_angular_velocity_groundtruth", "vehicle_attitude_setpoint",
            "vehicle_rates_setpoint",
        }
        if name == "paper-loop":
            expect.discard("sensor_combined")  # no [sensors]
        assert names == expect, name
        for t in PX4_MSGS:
            if t not in names:
                continue
            got = [(f.field_name, f.type_str) for f in topic(u, t).field_data]
            assert got == px4_fields(t), t
            assert got[0] == ("timestamp", "uint64_t")
        assert u.msg_info_dict["sys_name"] == "quatcopter"
        assert u.msg_info_dict["ver_sw"] == quatcopter.__version__
        assert name in u.msg_info_dict["scenario"]
        assert "[vehicle]" in "".join(u.msg_info_multiple_dict["scenario_toml"][0])
        assert u.initial_parameters["vehicle/mass"] == pytest.approx(
            runs[name][0].scenario.mass, rel=1e-7)


def f32(x):
    return np.asarray(x, dtype=np.float64).astype(np.float32)


def test_positions_round_trip_in_ned_to_float32(runs):
    worst = 0.0
    for name, (result, folder) in runs.items():
        log = result.log
        u = ulog_of(folder)
        us = np.round(log["t"] * 1e6).astype(np.uint64)
        sensed = "_est" if "x_est" in log else ""
        for t, suffix in [("vehicle_local_position_groundtruth", ""),
                          ("vehicle_local_position", sensed)]:
            d = topic(u, t).data
            assert np.array_equal(d["timestamp"], us), t
            # NED: x north = y, y east = x, z down = -z.
            for field, column, sign in [("x", "y", 1), ("y", "x", 1), ("z", "z", -1),
                                        ("vz", "vz", -1)]:
                want = sign * log[column + suffix] if field != "vz" else sign * log["vz" + suffix]
                assert np.array_equal(d[field], f32(want)), (name, t, field)
                worst = max(worst, float(np.max(np.abs(d[field] - want))))
            assert np.allclose(d["z"], -log["z" + suffix], rtol=2**-23, atol=0)
    print(f"largest |ULog - log| in position: {worst:.3g} m")


def rotate(q, v):
    """Hamilton quaternion (w, x, y, z) rotating v, row by row."""
    w, x, y, z = q
    R = np.array([
        [1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y)],
        [2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x)],
        [2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y)],
    ])
    return np.einsum("ijn,j->in", R, v)


def test_attitude_is_frd_to_ned_as_mavlink_reports_it(runs):
    # MAVLink's ATTITUDE_QUATERNION is frames::attitude_to_ned(q) with
    # qw >= 0, as float32: the body's forward, right and down axes mapped by
    # it are the log's forward, -left and -up mapped by the log's quaternion,
    # in NED.
    worst = 0.0
    for name, (result, folder) in runs.items():
        log = result.log
        d = topic(ulog_of(folder), "vehicle_attitude_groundtruth").data
        q_ned = np.array([d[f"q[{i}]"] for i in range(4)], dtype=np.float64)
        q_enu = np.array([log[c] for c in ("qw", "qx", "qy", "qz")])
        assert np.all(q_ned[0] >= 0)
        for v_flu in ([1.0, 0, 0], [0, 1.0, 0], [0, 0, 1.0]):
            v_flu = np.array(v_flu)
            v_frd = v_flu * [1, -1, -1]
            a = rotate(q_enu, v_flu)
            a_ned = np.array([a[1], a[0], -a[2]])
            b = rotate(q_ned, v_frd)
            err = float(np.max(np.abs(a_ned - b)))
            worst = max(worst, err)
            assert err < 1e-6, (name, err)
        rates = topic(ulog_of(folder), "vehicle_angular_velocity_groundtruth").data
        assert np.array_equal(rates["xyz[1]"], f32(-log["wy"]))
    print(f"largest axis difference through the ULog quaternion: {worst:.3g}")


def test_sensor_combined_reads_the_ideal_imu(runs):
    result, folder = runs["paper-circle-turbulence-noisy"]
    d = topic(ulog_of(folder), "sensor_combined").data
    log = result.log
    assert np.array_equal(d["gyro_rad[0]"], f32(log["wx"]))
    assert np.array_equal(d["gyro_rad[2]"], f32(-log["wz"]))
    # Flying a level circle, the accelerometer reads about g up (FRD: -z).
    az = d["accelerometer_m_s2[2]"]
    assert abs(float(np.median(az)) + 9.81) < 0.5
    assert np.all(d["gyro_integral_dt"] > 0)


def read_mcap(path: Path):
    with open(path, "rb") as f:
        reader = mcap_reader.make_reader(f)
        summary = reader.get_summary()
        messages = [(s, c, m) for s, c, m in reader.iter_messages(log_time_order=True)]
        attachments = list(reader.iter_attachments())
        metadata = list(reader.iter_metadata())
    return summary, messages, attachments, metadata


def test_mcap_validates_with_indexes_schemas_and_poses_equal_to_the_log(runs):
    for name, (result, folder) in runs.items():
        summary, messages, attachments, metadata = read_mcap(folder / "log.mcap")
        assert summary is not None and summary.statistics is not None
        assert summary.chunk_indexes, "chunked, indexed"
        assert summary.statistics.message_count == len(messages)
        for ch in summary.channels.values():
            assert ch.schema_id in summary.schemas, ch.topic
            assert summary.schemas[ch.schema_id].encoding == "jsonschema"
            assert ch.message_encoding == "json"
        topics = {c.topic for c in summary.channels.values()}
        expect = {"/scene", "/vehicle/transform", "/vehicle/pose", "/vehicle/log",
                  "/vehicle/body", "/vehicle/path"}
        if name != "paper-loop":
            expect.add("/vehicle/estimate/pose")
        assert topics == expect
        validators = {}
        poses = []
        for schema, channel, message in messages:
            v = validators.get(schema.id)
            if v is None:
                v = validators[schema.id] = jsonschema.Draft202012Validator(json.loads(schema.data))
            body = json.loads(message.data)
            v.validate(body)
            if channel.topic == "/vehicle/pose":
                poses.append((message.log_time, body))
        log = result.log
        assert [t for t, _ in poses] == list(np.round(log["t"] * 1e6).astype(np.int64) * 1000)
        p = np.array([[b["pose"]["position"][k] for k in "xyz"] for _, b in poses]).T
        q = np.array([[b["pose"]["orientation"][k] for k in "wxyz"] for _, b in poses]).T
        assert np.array_equal(p, np.array([log["x"], log["y"], log["z"]]))
        assert np.array_equal(q, np.array([log[c] for c in ("qw", "qx", "qy", "qz")]))
        assert [a.name for a in attachments] == ["scenario.toml"]
        assert metadata[0].name == "quatcopter" and metadata[0].metadata["vehicles"] == "vehicle"


def test_the_well_known_schemas_have_foxgloves_published_fields():
    pytest.importorskip("foxglove_schemas_protobuf")
    from importlib import import_module

    result = quatcopter.run(quatcopter.load("hover"))
    import tempfile

    with tempfile.TemporaryDirectory() as d:
        result.write(Path(d) / "r", formats="mcap")
        summary, _, _, _ = read_mcap(Path(d) / "r" / "log.mcap")

    def compare(schema, descriptor, path):
        props = schema.get("properties")
        if props is None:
            return
        fields = {f.name: f for f in descriptor.fields}
        assert set(props) == set(fields), (path, set(props) ^ set(fields))
        for k, s in props.items():
            f = fields[k]
            if s.get("type") == "array":
                s = s["items"]
            if f.message_type is not None and f.message_type.full_name.startswith("foxglove."):
                assert s.get("title") == f.message_type.full_name, (path, k)
                compare(s, f.message_type, f"{path}.{k}")

    seen = set()
    for schema in summary.schemas.values():
        if not schema.name.startswith("foxglove."):
            continue
        short = schema.name.split(".")[1]
        module = import_module(f"foxglove_schemas_protobuf.{short}_pb2")
        descriptor = getattr(module, short).DESCRIPTOR
        compare(json.loads(schema.data), descriptor, schema.name)
        seen.add(schema.name)
    assert seen == {"foxglove.PoseInFrame", "foxglove.FrameTransform", "foxglove.SceneUpdate"}


def test_python_export_equals_the_cli_and_write_byte_for_byte(cli, tmp_path):
    s = quatcopter.load("paper-circle")
    s.set("sim.duration", 2.0)
    s_file = tmp_path / "short.toml"
    s_file.write_text(s.to_toml())
    run_cli(cli, "run", str(s_file), "--out", str(tmp_path / "cli"), "--quiet", "--format", "ulog,mcap")
    plain = quatcopter.run(quatcopter.load(str(s_file))).write(tmp_path / "py")
    written = quatcopter.export(plain, to=["ulog", "mcap"])
    assert sorted(Path(p).name for p in written) == ["log.mcap", "log.ulg"]
    for f in ("log.ulg", "log.mcap"):
        assert (tmp_path / "cli" / f).read_bytes() == (Path(plain) / f).read_bytes(), f
    direct = quatcopter.run(quatcopter.load(str(s_file))).write(tmp_path / "direct", formats="ulog")
    assert (Path(direct) / "log.ulg").read_bytes() == (tmp_path / "cli" / "log.ulg").read_bytes()
    assert read_csv(Path(direct) / "log.csv").keys() == read_csv(tmp_path / "cli" / "log.csv").keys()


def test_bad_input_is_refused_with_what_would_do(tmp_path):
    result = quatcopter.run(quatcopter.load("hover"))
    with pytest.raises(ValueError, match="unknown format `ulg`: the formats are csv, ulog, mcap"):
        result.write(tmp_path / "r", formats=["ulg"])
    assert not (tmp_path / "r").exists()
    with pytest.raises(ValueError, match="there is no such folder"):
        quatcopter.export(tmp_path / "nothing", to="ulog")
    (tmp_path / "half").mkdir()
    (tmp_path / "half" / "log.csv").write_text("t\n0\n")
    with pytest.raises(ValueError, match="it has no scenario.toml, summary.json"):
        quatcopter.export(tmp_path / "half", to="mcap")
    assert [p.name for p in (tmp_path / "half").iterdir()] == ["log.csv"]

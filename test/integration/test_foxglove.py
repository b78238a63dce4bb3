"""The Foxglove bridge with real processes: a real WebSocket client (``websockets``)
speaks the Foxglove WebSocket protocol to a live bridge next to a live real-time plant,
decodes the CDR of what it receives with an independent decoder (mcap-ros2-support, from
the schema the bridge advertised), and sees a fault it requested (issue 17); and the
plant's state preview that the bridge reads instead of ``/grid/state``."""
from __future__ import annotations

import json
import socket
import struct
import subprocess
import time

import pytest

from upfc_ros.orchestration import readiness

pytestmark = pytest.mark.ros

SUBPROTOCOL = "foxglove.sdk.v1"
RATE = 30.0  # Hz, the bridge's --rate in this test (its default; the preview it reads is 60 Hz)
TOPICS = {"/grid/state": "upfc_ros_msgs/msg/GridState", "/upfc/command": "upfc_ros_msgs/msg/UpfcCommand",
          "/upfc/estimate": "upfc_ros_msgs/msg/ParameterEstimate",
          "/grid/diagnostics": "upfc_ros_msgs/msg/PlantDiagnostics",
          "/grid/executed_events": "upfc_ros_msgs/msg/GridEvent"}


def free_port() -> int:
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


class FoxgloveClient:
    """The client side of the Foxglove WebSocket protocol: advertisements, subscriptions,
    binary message data (opcode 1: subscription id u32, log time u64 ns, payload)."""

    def __init__(self, ws):
        self.ws = ws
        assert self.ws.subprotocol == SUBPROTOCOL
        self.channels: dict[str, dict] = {}
        self.decoders: dict[int, tuple[str, object]] = {}  # subscription id -> (topic, decode)
        self.info: dict = {}

    def read_advertisements(self, topics, timeout: float = 10.0) -> None:
        deadline = time.monotonic() + timeout
        while not set(topics) <= set(self.channels):
            assert time.monotonic() < deadline, f"advertised only {sorted(self.channels)}"
            msg = self.ws.recv(timeout=timeout)
            if isinstance(msg, str):
                d = json.loads(msg)
                if d["op"] == "serverInfo":
                    self.info = d
                for c in d.get("channels", []) if d["op"] == "advertise" else []:
                    self.channels[c["topic"]] = c

    def subscribe(self, *topics: str) -> None:
        from mcap.records import Schema
        from mcap_ros2.decoder import DecoderFactory
        subs = []
        for i, topic in enumerate(topics, start=len(self.decoders) + 1):
            c = self.channels[topic]
            schema = Schema(id=c["id"], name=c["schemaName"], encoding=c["schemaEncoding"],
                            data=c["schema"].encode())
            self.decoders[i] = (topic, DecoderFactory().decoder_for(c["encoding"], schema))
            subs.append({"id": i, "channelId": c["id"]})
        self.ws.send(json.dumps({"op": "subscribe", "subscriptions": subs}))

    def messages(self, seconds: float):
        """``(topic, log_time_ns, decoded message)`` received over ``seconds`` of wall time."""
        end = time.monotonic() + seconds
        while (left := end - time.monotonic()) > 0:
            try:
                msg = self.ws.recv(timeout=left)
            except TimeoutError:
                return
            if isinstance(msg, bytes) and msg[0] == 1:
                sub, log_time = struct.unpack_from("<IQ", msg, 1)
                topic, decode = self.decoders[sub]
                yield topic, log_time, decode(msg[13:])



def bridge_readers(ros_node, topic: str) -> int:
    return sum(i.node_name == "foxglove_bridge_readers" for i in ros_node.node.get_subscriptions_info_by_topic(topic))


def watching(ros_node, n: int):
    """The bridge holds ``n`` readers of the state preview, and never one of /grid/state."""
    return lambda: bridge_readers(ros_node, "/grid/_state_preview") == n and bridge_readers(ros_node, "/grid/state") == 0


def apply_event(ros_node, **fields):
    from upfc_ros_msgs.srv import ApplyEvent
    client = ros_node.node.create_client(ApplyEvent, "/grid/apply_event")
    ros_node.spin_until(client.service_is_ready, 20, "the plant's /grid/apply_event")
    req = ApplyEvent.Request()
    req.event.time = -1.0
    for k, v in fields.items():
        setattr(req.event, k, v)
    future = client.call_async(req)
    ros_node.spin_until(future.done, 20, "the answer of /grid/apply_event")
    return future.result()


def test_bridge_serves_the_live_grid(ros_procs, ros_node):
    from upfc_ros.bag.typedefs import message_definition
    port = free_port()
    bridge = ros_procs.start("foxglove_bridge", "--port", str(port), "--rate", str(RATE))
    with readiness.GraphWatcher() as w:
        w.wait(*readiness.bridge_ready(port), timeout=60.0, procs={"bridge": bridge})
    plant = ros_procs.start("plant", "--case", "two_machine", "--mode", "realtime", "--duration", "120")
    from websockets.sync.client import connect
    with connect(f"ws://127.0.0.1:{port}", subprotocols=[SUBPROTOCOL], open_timeout=10) as ws:
        fox = FoxgloveClient(ws)
        fox.read_advertisements(TOPICS)
        assert fox.info["name"] == "upfc_ros" and "time" in fox.info["capabilities"]
        for topic, typ in TOPICS.items():
            c = fox.channels[topic]
            assert (c["encoding"], c["schemaName"], c["schemaEncoding"]) == ("cdr", typ, "ros2msg")
            assert c["schema"] == message_definition(typ)
        # no client subscribed: no DDS reader (a reader more costs every writer a send)
        ros_node.spin_for(1.0)
        assert watching(ros_node, 0)()
        fox.subscribe("/grid/state", "/grid/executed_events")
        # the /grid/state channel is fed by the plant's preview, not by a reader of every state
        ros_node.spin_until(watching(ros_node, 1), 20, "the bridge's reader of the preview")
        with readiness.GraphWatcher() as w:
            w.wait(readiness.plant_ready(), timeout=60.0, procs={"plant": plant})

        # states: decimated to RATE per wall second, steps increasing, log time = sim time
        first = next((x for x in fox.messages(30.0) if x[0] == "/grid/state"), None)
        assert first is not None, "no /grid/state from the bridge in 30 s"
        # what the bridge sent while the plant came up waits in this socket: read it first
        for _ in fox.messages(1.0):
            pass
        t0 = time.monotonic()
        states = [m for topic, _, m in fox.messages(2.0) if topic == "/grid/state"]
        wall = time.monotonic() - t0
        ros_procs.check_alive(bridge, plant)
        assert 0.7 * RATE * wall <= len(states) <= 1.1 * RATE * wall + 2, (
            f"{len(states)} states in {wall:.2f} s: not {RATE:g} Hz")
        steps = [s.step for s in states]
        assert all(b > a for a, b in zip(steps, steps[1:])), steps
        assert states[-1].case_name == "two_machine" and list(states[-1].machine_names) == ["G1", "G2"]
        sim_span = states[-1].sim_time - states[0].sim_time
        assert 0.7 * wall < sim_span < 1.3 * wall + 0.1, f"{sim_span:.2f} s of sim time in {wall:.2f} s of real time"

        reply = apply_event(ros_node, kind="fault", target="L1", fraction=0.5)
        assert reply.accepted, reply.message
        fault, later = None, []
        for topic, log_time, m in fox.messages(5.0):
            if topic == "/grid/executed_events" and m.kind == "fault":
                fault = (log_time, m)
            elif topic == "/grid/state" and fault is not None:
                later.append((log_time, m))
                if len(later) >= 3:
                    break
        assert fault is not None, "no fault event on /grid/executed_events"
        log_time, ev = fault
        assert ev.target == "L1" and abs(ev.time - reply.scheduled_time) < 2e-3
        assert log_time == round(ev.time * 1e9)
        for log_time, s in later:
            assert log_time == s.stamp.sec * 1_000_000_000 + s.stamp.nanosec
            assert abs(log_time - s.sim_time * 1e9) < 1e3 and abs(s.sim_time - s.step * 1e-3) < 1e-9
            assert s.sim_time >= ev.time and len(s.active_faults) == 1
        # the client leaves the channel: the bridge drops its reader
        ws.send(json.dumps({"op": "unsubscribe", "subscriptionIds": [1]}))
        ros_node.spin_until(watching(ros_node, 0), 20, "the reader to go")


def test_plant_previews_its_states_decimated_in_wall_time(ros_procs, ros_node):
    """``/grid/_state_preview``: the plant's own ``/grid/state`` samples, byte for byte, at
    most PREVIEW_RATE per wall-clock second, also in lockstep, where the plant steps
    several thousand times a second (a decimation by steps would send far more)."""
    from rclpy.qos import HistoryPolicy, QoSProfile, ReliabilityPolicy
    from rclpy.serialization import deserialize_message
    from upfc_ros_msgs.msg import GridState

    from upfc_ros.nodes.foxglove_bridge import PREVIEW_RATE
    from upfc_ros.nodes.plant import parse_closing_line
    got: dict[str, list[bytes]] = {"/grid/_state_preview": [], "/grid/state": []}
    qos = QoSProfile(depth=10000, history=HistoryPolicy.KEEP_LAST, reliability=ReliabilityPolicy.RELIABLE)
    subs = [ros_node.node.create_subscription(GridState, topic, got[topic].append, qos, raw=True) for topic in got]
    plant = ros_procs.start("plant", "--case", "two_machine", "--mode", "lockstep", "--duration", "10",
                            "--min-subscribers", "1")
    ros_node.wait_matched(subs[0], timeout=60.0, procs=lambda: ros_procs.check_alive(plant))
    ros_node.spin_until(lambda: plant.poll() is not None, 120, "the plant's end")
    ros_node.spin_for(0.5)
    assert plant.returncode == 0, ros_procs.log(plant)
    final = parse_closing_line(ros_procs.log(plant))
    wall = final["wall_s"]  # s of wall clock the plant stepped
    previews = [(deserialize_message(d, GridState).step, bytes(d)) for d in got["/grid/_state_preview"]]
    steps = [k for k, _ in previews]
    assert final["steps_per_s"] > 2 * PREVIEW_RATE, final  # else a decimation by steps would look the same
    # wall-clock decimation: about PREVIEW_RATE a second, whatever the step rate (the reader
    # matched within the first fraction of a second; hence the lower bound's margin)
    assert 0.6 * PREVIEW_RATE * wall - 5 <= len(previews) <= 1.05 * PREVIEW_RATE * wall + 3, (
        f"{len(previews)} previews in {wall:.2f} s of stepping at {final['steps_per_s']:.0f} steps/s")
    assert all(b > a for a, b in zip(steps, steps[1:])) and steps[-1] >= 10000 - 0.5 * final["steps_per_s"]
    # the same samples as /grid/state: every preview whose step the test also got there is identical.
    # The lockstep plant does not wait for this reader, so on a loaded machine it gets only part of
    # /grid/state (93 of 226 previewed steps in a fresh-clone CI run beside a report build); 20 keep
    # the byte comparison from being vacuous.
    states = {deserialize_message(d, GridState).step: bytes(d) for d in got["/grid/state"]}
    common = [k for k in steps if k in states]
    assert len(common) >= 20, f"{len(common)} of {len(steps)} previewed steps also received"
    assert all(states[k] == d for k, d in previews if k in states)


def test_bridge_refuses_a_port_in_use():
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        s.listen()
        port = s.getsockname()[1]
        r = subprocess.run(["ros2", "run", "upfc_ros", "foxglove_bridge", "--port", str(port)],
                           capture_output=True, text=True, timeout=60)
    assert r.returncode == 2, r.stdout + r.stderr
    lines = r.stderr.strip().splitlines()
    assert len(lines) == 1, r.stderr
    assert f"127.0.0.1:{port}" in lines[0] and "in use" in lines[0] and "--port" in lines[0]


def test_launch_with_foxglove_stops_at_once_on_a_port_in_use(tmp_path):
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        s.listen()
        port = s.getsockname()[1]
        t0 = time.monotonic()
        r = subprocess.run(["upfc-ros", "launch", "two_machine_fault", "--foxglove", str(port), "--out", str(tmp_path)],
                           capture_output=True, text=True, timeout=120)
    assert r.returncode == 2, r.stdout + r.stderr
    assert r.stderr.strip().splitlines() == [
        f"upfc-ros launch: foxglove_bridge: cannot listen on 127.0.0.1:{port} (Failed to bind port: Address "
        f"already in use (os error 98)); stop what holds it or choose another port (--port N, -p port:=N; "
        f"upfc-ros launch --foxglove N)"]
    assert time.monotonic() - t0 < 60 and not list(tmp_path.iterdir())   # nothing else started

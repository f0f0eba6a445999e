#!/usr/bin/env python3
"""Interoperability of reform's MAVLink code with pymavlink (a MAVLink implementation that
others wrote), over loopback with ports chosen by the OS. Every wait is bounded.

  python3 scripts/pymavlink_interop.py [PATH_TO_REFORM_BINARY]

1. `reform mavlink serve-sim` serves the sample plan's three vehicles; pymavlink, speaking
   MAVLink 1 (its default), connects by udpout, sees HEARTBEAT (fixed wing),
   GLOBAL_POSITION_INT, ATTITUDE and VFR_HUD, downloads vehicle 1's mission, fetches its
   parameters (read-only: a PARAM_SET comes back unchanged) and gets COMMAND_ACKs (ACCEPTED
   with AUTOPILOT_VERSION for REQUEST_MESSAGE, UNSUPPORTED for arming).
2. `reform export --format wpl` writes the missions; pymavlink's MAVWPLoader reads them, and
   pymavlink uploads vehicle 2's to the served vehicle 2 (MISSION_COUNT / MISSION_REQUEST_INT
   / MISSION_ITEM_INT / MISSION_ACK), which then flies it and reports MISSION_CURRENT.
3. pymavlink plays a vehicle (MAVLink 2, on udpin) and `reform mavlink upload` uploads to it.

Prints 'N passed, N failed' and exits non-zero on any failure.
"""
import json
import os
import socket
import subprocess
import sys
import tempfile
import threading
import time

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(HERE)
PLAN = os.path.join(HERE, "interop_plan.json")
HOME = "47.397742,8.545594,488"
WAIT_S = 5.0  # bound of any single wait for a message (loopback answers in microseconds)

results = []


def check(name, ok, detail=""):
    results.append((name, bool(ok)))
    print(("ok   " if ok else "FAIL ") + name + ("" if ok else f": {detail}"), flush=True)


def free_udp_port():
    s = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
    s.bind(("127.0.0.1", 0))
    port = s.getsockname()[1]
    s.close()
    return port


def recv(conn, types, timeout=WAIT_S):
    return conn.recv_match(type=types, blocking=True, timeout=timeout)


def vehicle_role(port):
    """pymavlink as a vehicle on udpin:127.0.0.1:PORT (MAVLink 2); accepts one upload and
    prints the item count it got."""
    from pymavlink import mavutil

    conn = mavutil.mavlink_connection(f"udpin:127.0.0.1:{port}", source_system=1, source_component=1)
    deadline = time.time() + 20
    count = None
    items = {}
    while time.time() < deadline:
        m = recv(conn, ["MISSION_COUNT", "MISSION_ITEM_INT", "HEARTBEAT"], timeout=1)
        if m is None:
            continue
        t = m.get_type()
        if t == "HEARTBEAT":
            conn.mav.heartbeat_send(mavutil.mavlink.MAV_TYPE_FIXED_WING, mavutil.mavlink.MAV_AUTOPILOT_GENERIC, 0, 0, 0)
            continue
        if t == "MISSION_COUNT":
            count = m.count
        elif t == "MISSION_ITEM_INT":
            items[m.seq] = m
        if count is not None:
            nxt = next((k for k in range(count) if k not in items), None)
            if nxt is None:
                conn.mav.mission_ack_send(m.get_srcSystem(), m.get_srcComponent(), mavutil.mavlink.MAV_MISSION_ACCEPTED)
                print(f"RECEIVED {count}", flush=True)
                last = items[count - 1]
                print(f"LAST {last.command} {last.param3}", flush=True)
                return 0
            conn.mav.mission_request_int_send(m.get_srcSystem(), m.get_srcComponent(), nxt)
    print("TIMEOUT", flush=True)
    return 1


def main():
    reform = sys.argv[1] if len(sys.argv) > 1 else os.path.join(ROOT, "target", "debug", "reform")
    from pymavlink import mavutil, mavwp

    check("pymavlink speaks MAVLink 1 by default", mavutil.mavlink.WIRE_PROTOCOL_VERSION == "1.0")

    # 1. Watch and download from served vehicles.
    server = subprocess.Popen(
        [reform, "mavlink", "serve-sim", PLAN, "--home", HOME, "--base-port", "0",
         "--speed-up", "5", "--duration-s", "12"],
        stdout=subprocess.PIPE, text=True)
    served = []
    for _ in range(3):
        f = server.stdout.readline().split()
        served.append((f[0], int(f[2]), f[4], int(f[5].lstrip("("))))
    name, sysid, addr, n_items = served[0]
    conn = mavutil.mavlink_connection(f"udpout:{addr}", source_system=255, source_component=190)
    conn.mav.heartbeat_send(mavutil.mavlink.MAV_TYPE_GCS, mavutil.mavlink.MAV_AUTOPILOT_INVALID, 0, 0, 0)
    hb = conn.wait_heartbeat(timeout=WAIT_S)
    check("served vehicle answers a v1 GCS with HEARTBEAT (fixed wing)",
          hb is not None and hb.type == mavutil.mavlink.MAV_TYPE_FIXED_WING and hb.get_srcSystem() == sysid, hb)
    for t in ["GLOBAL_POSITION_INT", "ATTITUDE", "VFR_HUD"]:
        m = recv(conn, [t])
        check(f"served vehicle streams {t}", m is not None)
    gpi = recv(conn, ["GLOBAL_POSITION_INT"])
    check("position near home, 100 m above it",
          gpi is not None and abs(gpi.lat / 1e7 - 47.397742) < 0.01 and gpi.relative_alt == 100000, gpi)

    cur = recv(conn, ["MISSION_CURRENT"])
    # (MAVLink 1 carries no extension fields, so no `total` here.)
    check("served vehicle reports MISSION_CURRENT within its mission",
          cur is not None and cur.seq < n_items, cur)

    conn.mav.mission_request_list_send(sysid, 1)
    c = recv(conn, ["MISSION_COUNT"])
    check("MISSION_COUNT of the served mission", c is not None and c.count == n_items, c)
    got = []
    if c is not None:
        for seq in range(c.count):
            conn.mav.mission_request_int_send(sysid, 1, seq)
            it = recv(conn, ["MISSION_ITEM_INT"])
            if it is None or it.seq != seq:
                break
            got.append(it)
        conn.mav.mission_ack_send(sysid, 1, mavutil.mavlink.MAV_MISSION_ACCEPTED)
    check("mission downloaded item by item", c is not None and len(got) == c.count, len(got))
    check("download ends with NAV_LOITER_UNLIM on the target circle (anticlockwise, 200 m)",
          got and got[-1].command == 17 and abs(got[-1].param3 + 200.0) < 1e-3)

    # Parameters and commands, as a ground station asks for them when it connects.
    conn.param_fetch_all()
    params, count = {}, None
    deadline = time.time() + WAIT_S
    while time.time() < deadline and (count is None or len(params) < count):
        p = recv(conn, ["PARAM_VALUE"], timeout=1)
        if p is not None:
            count = p.param_count
            params[p.param_id] = p.param_value
    check("PARAM_REQUEST_LIST gives every parameter", count is not None and len(params) == count, params)
    with open(PLAN) as f:
        planned = json.load(f)["vehicles"][0]
    check("parameters carry the plan (SYSID_THISMAV, RF_RADIUS_M, RF_SPEED_MPS)",
          params.get("SYSID_THISMAV") == sysid
          and abs(params.get("RF_RADIUS_M", 0) - planned["path"]["radius_m"]) < 1e-4 * planned["path"]["radius_m"]
          and abs(params.get("RF_SPEED_MPS", 0) - planned["speed_mps"]) < 1e-4 * planned["speed_mps"], params)
    conn.mav.param_set_send(sysid, 1, b"RF_RADIUS_M", 1.0, mavutil.mavlink.MAV_PARAM_TYPE_REAL32)
    p = recv(conn, ["PARAM_VALUE"])
    check("PARAM_SET is answered with the value unchanged (read-only)",
          p is not None and p.param_id == "RF_RADIUS_M" and p.param_value == params.get("RF_RADIUS_M"), p)
    conn.mav.command_long_send(sysid, 1, mavutil.mavlink.MAV_CMD_REQUEST_MESSAGE, 0, 148, 0, 0, 0, 0, 0, 0)
    ack = recv(conn, ["COMMAND_ACK"])
    check("REQUEST_MESSAGE(AUTOPILOT_VERSION) is acknowledged ACCEPTED",
          ack is not None and ack.command == mavutil.mavlink.MAV_CMD_REQUEST_MESSAGE
          and ack.result == mavutil.mavlink.MAV_RESULT_ACCEPTED, ack)
    ver = recv(conn, ["AUTOPILOT_VERSION"])
    check("... then AUTOPILOT_VERSION follows, uid = system id", ver is not None and ver.uid == sysid, ver)
    conn.mav.command_long_send(sysid, 1, mavutil.mavlink.MAV_CMD_COMPONENT_ARM_DISARM, 0, 1, 0, 0, 0, 0, 0, 0)
    ack = recv(conn, ["COMMAND_ACK"])
    check("an action command is acknowledged UNSUPPORTED",
          ack is not None and ack.command == mavutil.mavlink.MAV_CMD_COMPONENT_ARM_DISARM
          and ack.result == mavutil.mavlink.MAV_RESULT_UNSUPPORTED, ack)

    # 2. reform's WPL read by pymavlink's loader, uploaded by pymavlink to vehicle 2.
    out = tempfile.mkdtemp(prefix="reform-interop-")
    r = subprocess.run([reform, "export", PLAN, "--home", HOME, "--format", "wpl", "--out", out],
                       capture_output=True, text=True, timeout=60)
    check("reform export --format wpl", r.returncode == 0, r.stderr)
    loader = mavwp.MAVWPLoader()
    n = loader.load(os.path.join(out, "uav2.waypoints"))
    check("MAVWPLoader reads reform's WPL (home + items)", n == served[1][3] + 1, n)
    home = loader.wp(0)
    check("WPL home is the --home point", abs(home.x - 47.397742) < 1e-7 and abs(home.z - 488) < 1e-3)

    name2, sys2, addr2, _ = served[1]
    conn2 = mavutil.mavlink_connection(f"udpout:{addr2}", source_system=255, source_component=190)
    conn2.mav.heartbeat_send(mavutil.mavlink.MAV_TYPE_GCS, mavutil.mavlink.MAV_AUTOPILOT_INVALID, 0, 0, 0)
    conn2.wait_heartbeat(timeout=WAIT_S)
    items = [loader.wp(k) for k in range(1, n)]
    conn2.mav.mission_count_send(sys2, 1, len(items))
    ack = None
    deadline = time.time() + 15
    while time.time() < deadline:
        m = recv(conn2, ["MISSION_REQUEST_INT", "MISSION_REQUEST", "MISSION_ACK"])
        if m is None:
            continue  # the vehicle side re-sends its request on time-out
        if m.get_type() == "MISSION_ACK":
            ack = m
            break
        w = items[m.seq]
        conn2.mav.mission_item_int_send(sys2, 1, m.seq, w.frame, w.command, 0, w.autocontinue,
                                        w.param1, w.param2, w.param3, w.param4,
                                        int(round(w.x * 1e7)), int(round(w.y * 1e7)), w.z)
    check("pymavlink upload to a served vehicle is accepted",
          ack is not None and ack.type == mavutil.mavlink.MAV_MISSION_ACCEPTED, ack)
    cur = recv(conn2, ["MISSION_CURRENT"])
    check("the vehicle flies the uploaded mission: MISSION_CURRENT within it",
          cur is not None and cur.seq < len(items), cur)

    # Garbage on the port does not stop the endpoint.
    raw = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
    host, port = addr2.rsplit(":", 1)
    for k in range(10):
        raw.sendto(bytes([0xFE, k, 0x55, 0xFD, 9, 9, 9]), (host, int(port)))
    conn2.mav.mission_request_list_send(sys2, 1)
    c2 = recv(conn2, ["MISSION_COUNT"])
    check("after garbage the endpoint still answers, with the uploaded count",
          c2 is not None and c2.count == len(items), c2)
    conn2.mav.mission_ack_send(sys2, 1, mavutil.mavlink.MAV_MISSION_ACCEPTED)

    # 3. pymavlink as a vehicle (MAVLink 2), reform uploads.
    port = free_udp_port()
    env = dict(os.environ, MAVLINK20="1")
    vehicle = subprocess.Popen([sys.executable, __file__, "--vehicle-role", str(port)],
                               stdout=subprocess.PIPE, text=True, env=env)
    time.sleep(1.0)  # let it bind its port
    up = subprocess.run([reform, "mavlink", "upload", PLAN, "--home", HOME,
                         "--vehicle", f"uav3=udpout:127.0.0.1:{port}",
                         "--retry-timeout-ms", "300", "--total-timeout-s", "15"],
                        capture_output=True, text=True, timeout=60)
    check("reform mavlink upload to a pymavlink vehicle is accepted",
          up.returncode == 0 and "uav3: accepted" in up.stdout, up.stdout + up.stderr)
    try:
        vout, _ = vehicle.communicate(timeout=25)
    except subprocess.TimeoutExpired:
        vehicle.kill()
        vout, _ = vehicle.communicate()
    check("the pymavlink vehicle got every item", f"RECEIVED {served[2][3]}" in vout, vout)
    check("...ending with the loiter", "LAST 17 -200.0" in vout, vout)

    # Server ends by itself; its final counts show the one upload to vehicle 2.
    try:
        sout, _ = server.communicate(timeout=40)
    except subprocess.TimeoutExpired:
        server.kill()
        sout, _ = server.communicate()
    check("serve-sim exits cleanly", server.returncode == 0, server.returncode)
    check("serve-sim counted the garbage of vehicle 2",
          any(line.startswith(name2 + ":") and '"malformed_datagrams":10' in line for line in sout.splitlines()), sout)

    passed = sum(ok for _, ok in results)
    failed = len(results) - passed
    print(f"{passed} passed, {failed} failed")
    return 0 if failed == 0 else 1


if __name__ == "__main__":
    if len(sys.argv) == 3 and sys.argv[1] == "--vehicle-role":
        sys.exit(vehicle_role(int(sys.argv[2])))
    sys.exit(main())

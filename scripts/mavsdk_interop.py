#!/usr/bin/env python3
"""Interoperability of reform's simulated vehicles with MAVSDK (mavsdk 4.1.0 from PyPI: the
native binding of the C++ MAVSDK library that PX4's ground software uses), over loopback with
ports chosen by the OS. Every wait is bounded.

  python3 scripts/mavsdk_interop.py [PATH_TO_REFORM_BINARY]

`reform plan --json` plans the paper's case; `reform export` writes its missions (WPL and
GeoJSON); `reform mavlink serve-sim` serves the plan with its defaults (the SITL home, the
simulator flying the plan) on ports from the OS. Then, for each served vehicle, MAVSDK as a
ground station:

1. connects (udpout) and discovers the autopilot with the vehicle's system id;
2. watches its telemetry for TELEMETRY_WATCH_S: position (within CROSS_TRACK_TOL_M of the
   planned path, at the flight altitude), heading (within HEADING_TOL_DEG of the path's
   tangent there), ground speed (within SPEED_TOL_MPS of the planned speed), flight mode
   MISSION, in the air, and the home position at the SITL default;
3. downloads the mission with `mission_raw` and compares it item by item with the vehicle's
   WPL file from `reform export` (command, frame, params as f32, latitude and longitude in
   1e-7 degrees, altitude);
4. reads the parameters (`RF_RADIUS_M`, `RF_SPEED_MPS` equal the plan's, as f32; all of them);
5. uploads with `mission_raw` a new mission ahead of the vehicle (three waypoints and a loiter),
   which the vehicle then flies: MAVSDK's mission progress advances to the loiter, and a
   download gives back what was uploaded.

And the other way round: MAVSDK plays the vehicle (an autopilot server component with
`MissionRawServer` on udpin, port from the OS) and `reform mavlink upload` uploads uav1's
mission to it; MAVSDK's incoming mission equals the exported WPL item by item.

Prints one line per check and 'N passed, N failed'; exits non-zero on any failure.
"""
import json
import math
import os
import struct
import subprocess
import sys
import tempfile
import threading
import time

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(HERE)
SITL_HOME = (47.397742, 8.545594, 488.0)  # serve-sim's default --home
ALT_M = 100.0  # serve-sim's default flight altitude above home
SPEED_UP = 10.0  # simulated seconds per wall second
WAIT_S = 5.0  # bound of a single wait for MAVSDK (discovery, a transfer)
TELEMETRY_WATCH_S = 2.0  # wall seconds of telemetry watched per vehicle (20 s simulated)
# The simulator follows the planned path to about 1 m (docs/sim.md); telemetry positions are
# 1e-7 degrees (1 cm), sampled at 5 Hz.
CROSS_TRACK_TOL_M = 3.0
# Heading is the air heading, equal to the course in calm air; L1 corrections are a few
# degrees at most; GLOBAL_POSITION_INT carries it to 0.01 degrees.
HEADING_TOL_DEG = 5.0
# The time keeping corrects the planned speed by 0.2 m/s per metre of along-track lag.
SPEED_TOL_MPS = 1.0
ALT_TOL_M = 0.01

results = []


def check(name, ok, detail=""):
    results.append((name, bool(ok)))
    print(("ok   " if ok else "FAIL ") + name + ("" if ok else f": {detail}"), flush=True)


# Local frame about the home point: WGS84 meridian and prime-vertical radii at the home
# latitude (within 5 cm of reform's azimuthal equidistant frame over the plan's 1 km).
A = 6378137.0
E2 = 6.69437999014e-3


def local_of(lat_deg, lon_deg):
    lat0 = math.radians(SITL_HOME[0])
    w = math.sqrt(1.0 - E2 * math.sin(lat0) ** 2)
    m, n = A * (1.0 - E2) / w ** 3, A / w
    return (math.radians(lon_deg - SITL_HOME[1]) * n * math.cos(lat0),
            math.radians(lat_deg - SITL_HOME[0]) * m)


def reference_of(geojson, vehicle_id):
    """The vehicle's planned path (polyline vertices, local frame) and its loiter circle
    (centre, radius, anticlockwise) from reform's GeoJSON export."""
    path, speed, loiter, vehicle = None, None, None, None
    for f in geojson["features"]:
        p = f["properties"]
        if p.get("vehicle_id") != vehicle_id:
            continue
        if f["geometry"]["type"] == "LineString":
            path = [local_of(lat, lon) for lon, lat in f["geometry"]["coordinates"]]
            speed = p["speed_mps"]
            vehicle = p
        elif p.get("command") == 17:
            lon, lat = f["geometry"]["coordinates"][:2]
            loiter = (local_of(lat, lon), abs(p["params"][2]), p["params"][2] < 0)
    return path, speed, loiter, vehicle


def closest_on_reference(x, y, path, loiter):
    """Distance from (x, y) to the path or the loiter circle, and the compass course of the
    reference there, degrees."""
    best = (float("inf"), 0.0)
    for (ax, ay), (bx, by) in zip(path, path[1:]):
        dx, dy = bx - ax, by - ay
        l2 = dx * dx + dy * dy
        if l2 == 0:
            continue
        t = max(0.0, min(1.0, ((x - ax) * dx + (y - ay) * dy) / l2))
        d = math.hypot(x - ax - t * dx, y - ay - t * dy)
        if d < best[0]:
            best = (d, math.degrees(math.atan2(dx, dy)) % 360)
    if loiter is not None:
        (cx, cy), r, ccw = loiter
        d = abs(math.hypot(x - cx, y - cy) - r)
        if d < best[0]:
            radial = math.atan2(y - cy, x - cx)
            tangent = radial + (math.pi / 2 if ccw else -math.pi / 2)
            best = (d, (90 - math.degrees(tangent)) % 360)
    return best


def angle_diff_deg(a, b):
    return abs((a - b + 180) % 360 - 180)


def f32(v):
    """v rounded to the nearest f32, as MAVLink carries it."""
    return struct.unpack("f", struct.pack("f", float(v)))[0]


def parse_wpl(path):
    """reform's QGC WPL 110 file: the items after the home line, as the fields MAVLink
    carries (f32 params and altitude, 1e-7 degree integers)."""

    with open(path) as f:
        lines = f.read().splitlines()
    assert lines[0].startswith("QGC WPL 110"), lines[0]
    items = []
    for line in lines[2:]:
        c = line.split("\t")
        items.append(dict(frame=int(c[2]), command=int(c[3]),
                          params=[f32(c[k]) for k in range(4, 8)],
                          x=int(round(float(c[8]) * 1e7)), y=int(round(float(c[9]) * 1e7)),
                          z=f32(c[10]), autocontinue=int(c[11])))
    return items


def same_item(a, b):
    return (a["frame"] == b.frame and a["command"] == b.command
            and a["params"] == [b.param1, b.param2, b.param3, b.param4]
            and a["x"] == b.x and a["y"] == b.y and a["z"] == b.z
            and a["autocontinue"] == b.autocontinue)


class Watched:
    """One served vehicle as MAVSDK sees it: its connection, plugins and telemetry samples."""

    def __init__(self, mavsdk, name, sysid, addr, n_items, geojson):
        from mavsdk.plugins.mission_raw import MissionRaw
        from mavsdk.plugins.param import Param
        from mavsdk.plugins.telemetry import Telemetry

        self.name, self.sysid, self.n_items = name, sysid, n_items
        self.gcs = mavsdk.Mavsdk(mavsdk.Configuration.create_with_component_type(
            mavsdk.ComponentType.GROUND_STATION))
        r = self.gcs.add_any_connection(f"udpout://{addr}")
        self.system = self.gcs.first_autopilot(WAIT_S)
        check(f"{name}: MAVSDK connects (udpout://{addr}) and discovers autopilot system {sysid}",
              r == mavsdk.ConnectionResult.SUCCESS and self.system is not None
              and self.system.get_system_id() == sysid, (r, self.system))
        self.path, self.speed, self.loiter, self.plan_vehicle = reference_of(geojson, name)
        self.samples, self.lock, self.subs = [], threading.Lock(), []
        if self.system is None:
            return
        self.telemetry = Telemetry(self.system)
        self.mission, self.param = MissionRaw(self.system), Param(self.system)
        self.subs = [
            (self.telemetry.subscribe_position(self.on_sample("position"), None),
             self.telemetry.unsubscribe_position),
            (self.telemetry.subscribe_fixedwing_metrics(self.on_sample("metrics"), None),
             self.telemetry.unsubscribe_fixedwing_metrics),
        ]

    def on_sample(self, kind):
        def record(value, _):
            with self.lock:
                self.samples.append((kind, value))
        return record

    def close(self):
        for handle, unsubscribe in self.subs:
            unsubscribe(handle)
        self.gcs.destroy()


def check_telemetry(w):
    """The telemetry MAVSDK received while every vehicle flew its planned path."""
    from mavsdk.plugins.telemetry import FlightMode

    name, path, loiter, speed, telemetry = w.name, w.path, w.loiter, w.speed, w.telemetry
    for handle, unsubscribe in w.subs:
        unsubscribe(handle)
    w.subs = []
    with w.lock:
        got = list(w.samples)
    positions = [p for k, p in got if k == "position"]
    metrics = [m for k, m in got if k == "metrics"]
    xt, alt_err = 0.0, 0.0
    for p in positions:
        x, y = local_of(p.latitude_deg, p.longitude_deg)
        d, _ = closest_on_reference(x, y, path, loiter)
        xt = max(xt, d)
        alt_err = max(alt_err, abs(p.relative_altitude_m - ALT_M),
                      abs(p.absolute_altitude_m - SITL_HOME[2] - ALT_M))
    check(f"{name}: {len(positions)} positions within {CROSS_TRACK_TOL_M} m of the planned path "
          f"(max {xt:.2f} m) at {ALT_M} m above home", len(positions) >= 5 and xt <= CROSS_TRACK_TOL_M
          and alt_err <= ALT_TOL_M, (len(positions), xt, alt_err))
    speeds = [m.groundspeed_m_s for m in metrics]
    v = telemetry.velocity_ned()
    ground = math.hypot(v.north_m_s, v.east_m_s)
    check(f"{name}: ground speed {min(speeds, default=0):.2f}-{max(speeds, default=0):.2f} m/s "
          f"(VFR_HUD) and {ground:.2f} m/s (GLOBAL_POSITION_INT) at the planned {speed:.2f} m/s "
          f"(within {SPEED_TOL_MPS})",
          speeds and all(abs(s - speed) <= SPEED_TOL_MPS for s in speeds)
          and abs(ground - speed) <= SPEED_TOL_MPS, (speeds, ground))
    # Heading against the tangent at the position of the same GLOBAL_POSITION_INT: read the
    # position before and after the heading and keep a reading where they are the same
    # message (at 10x a vehicle on a 150 m arc turns 15 deg between two messages).
    for _ in range(50):
        before = telemetry.position()
        heading = telemetry.heading().heading_deg
        p = telemetry.position()
        if (before.latitude_deg, before.longitude_deg) == (p.latitude_deg, p.longitude_deg):
            break
        time.sleep(0.01)
    x, y = local_of(p.latitude_deg, p.longitude_deg)
    _, course = closest_on_reference(x, y, path, loiter)
    check(f"{name}: heading {heading:.1f} deg along the path's tangent {course:.1f} deg "
          f"(within {HEADING_TOL_DEG} deg)", angle_diff_deg(heading, course) <= HEADING_TOL_DEG,
          (heading, course))
    mode, in_air, armed = telemetry.flight_mode(), telemetry.in_air(), telemetry.armed()
    check(f"{name}: flight mode {FlightMode(mode).name}, in air {in_air}, armed {armed}",
          mode == FlightMode.MISSION and in_air and armed, (mode, in_air, armed))
    home = telemetry.home()
    check(f"{name}: home {home.latitude_deg:.6f}, {home.longitude_deg:.6f}, "
          f"{home.absolute_altitude_m:.1f} m is the SITL default",
          abs(home.latitude_deg - SITL_HOME[0]) < 1e-7 and abs(home.longitude_deg - SITL_HOME[1]) < 1e-7
          and abs(home.absolute_altitude_m - SITL_HOME[2]) < 1e-3, home)


def check_mission_and_params(w, reform_out):
    from mavsdk.plugins.mission_raw import MissionItem

    name, sysid, n_items = w.name, w.sysid, w.n_items
    telemetry, mission, param, plan_vehicle = w.telemetry, w.mission, w.param, w.plan_vehicle
    # 3. mission_raw download against reform export.
    exported = parse_wpl(os.path.join(reform_out, f"{name}.waypoints"))
    downloaded = mission.download_mission()
    check(f"{name}: mission_raw downloads {len(downloaded)} items, exactly the "
          f"{len(exported)} of reform export's {name}.waypoints",
          len(downloaded) == len(exported) == n_items
          and all(same_item(a, b) for a, b in zip(exported, downloaded))
          and [b.seq for b in downloaded] == list(range(n_items)),
          [(a, str(b)) for a, b in zip(exported, downloaded) if not same_item(a, b)][:2])

    # 4. Parameters.
    radius = param.get_param_float("RF_RADIUS_M")
    planned_speed = param.get_param_float("RF_SPEED_MPS")
    check(f"{name}: parameters RF_RADIUS_M {radius} and RF_SPEED_MPS {planned_speed:.4f} are the plan's",
          radius == f32(plan_vehicle["radius_m"]) and planned_speed == f32(plan_vehicle["speed_mps"]),
          (radius, planned_speed, plan_vehicle))
    everything = param.get_all_params()
    names = sorted(p.name for p in everything.float_params)
    check(f"{name}: get_all_params lists {len(names)} parameters with SYSID_THISMAV = {sysid}",
          {"SYSID_THISMAV", "RF_RADIUS_M", "RF_SPEED_MPS", "RF_FORM_TIME_S"} <= set(names)
          and any(p.name == "SYSID_THISMAV" and p.value == sysid for p in everything.float_params),
          names)

    # 5. Upload a mission ahead of the vehicle; it flies it and MAVSDK sees the progress.
    p = telemetry.position()
    track = math.radians(telemetry.heading().heading_deg)
    x0, y0 = local_of(p.latitude_deg, p.longitude_deg)
    lat0 = math.radians(SITL_HOME[0])

    def wgs84(dx, dy):
        w = math.sqrt(1.0 - E2 * math.sin(lat0) ** 2)
        m, n = A * (1.0 - E2) / w ** 3, A / w
        return (int(round((SITL_HOME[0] + math.degrees(dy / m)) * 1e7)),
                int(round((SITL_HOME[1] + math.degrees(dx / (n * math.cos(lat0)))) * 1e7)))

    items = []
    for k, ahead in enumerate([150.0, 300.0, 450.0]):
        lat, lon = wgs84(x0 + ahead * math.sin(track), y0 + ahead * math.cos(track))
        items.append(MissionItem(seq=k, frame=3, command=16, current=int(k == 0), autocontinue=1,
                                 param2=10.0, x=lat, y=lon, z=ALT_M, mission_type=0))
    lat, lon = wgs84(x0 + 600.0 * math.sin(track), y0 + 600.0 * math.cos(track))
    items.append(MissionItem(seq=3, frame=3, command=17, autocontinue=1, param3=-160.0,
                             x=lat, y=lon, z=ALT_M, mission_type=0))
    progress, plock = [], threading.Lock()

    def on_progress(pr, _):
        with plock:
            progress.append((pr.current, pr.total))

    sub = mission.subscribe_mission_progress(on_progress, None)
    try:
        mission.upload_mission(items)
        uploaded = True
    except Exception as e:  # MissionRawError names the result
        uploaded = False
        check(f"{name}: mission_raw upload of 4 items", False, e)
    if uploaded:
        check(f"{name}: mission_raw upload of 4 items (3 waypoints ahead, a loiter) is accepted", True)
        deadline = time.time() + 900.0 / (18.0 * SPEED_UP) + WAIT_S
        while time.time() < deadline:
            with plock:
                if any(c == 3 for c, _ in progress):
                    break
            time.sleep(0.05)
        with plock:
            seen = list(progress)
        currents = [c for c, _ in seen]
        check(f"{name}: the vehicle flies it: mission progress {currents} advances to the loiter "
              f"(item 3 of {seen[-1][1] if seen else '?'})",
              currents and currents == sorted(currents) and currents[-1] == 3
              and seen[-1][1] == 4 and len(set(currents)) >= 2, seen)
        back = mission.download_mission()
        check(f"{name}: a download gives back the 4 uploaded items",
              [(b.command, b.x, b.y, b.z, b.param3) for b in back]
              == [(i.command, i.x, i.y, i.z, i.param3) for i in items], [str(b) for b in back])
    mission.unsubscribe_mission_progress(sub)


def free_udp_port():
    import socket

    s = socket.socket(socket.AF_INET, socket.SOCK_DGRAM)
    s.bind(("127.0.0.1", 0))
    port = s.getsockname()[1]
    s.close()
    return port


def check_upload_to_mavsdk_vehicle(mavsdk, reform, plan_path, reform_out):
    """MAVSDK as the vehicle (an autopilot server component with MissionRawServer on udpin);
    `reform mavlink upload` uploads uav1's mission to it."""
    from mavsdk.plugins.mission_raw_server import MissionRawServer, MissionRawServerResult

    port = free_udp_port()
    vehicle = mavsdk.Mavsdk(mavsdk.Configuration.create_with_component_type(mavsdk.ComponentType.AUTOPILOT))
    try:
        vehicle.add_any_connection(f"udpin://127.0.0.1:{port}")
        server = MissionRawServer(vehicle.server_component())
        incoming, lock = [], threading.Lock()

        def on_mission(result, plan, _):
            with lock:
                incoming.append((result, plan.mission_items))

        server.subscribe_incoming_mission(on_mission, None)
        home = ",".join(str(v) for v in SITL_HOME)
        up = subprocess.run([reform, "mavlink", "upload", plan_path, "--home", home,
                             "--vehicle", f"uav1=udpout:127.0.0.1:{port}",
                             "--retry-timeout-ms", "300", "--total-timeout-s", "15"],
                            capture_output=True, text=True, timeout=60)
        check(f"reform mavlink upload to a MAVSDK vehicle (MissionRawServer, udpin :{port}) is accepted",
              up.returncode == 0 and "uav1: accepted" in up.stdout, up.stdout + up.stderr)
        deadline = time.time() + WAIT_S
        while time.time() < deadline:
            with lock:
                if incoming:
                    break
            time.sleep(0.05)
        with lock:
            got = list(incoming)
        exported = parse_wpl(os.path.join(reform_out, "uav1.waypoints"))
        items = got[0][1] if got else []
        check(f"the MAVSDK vehicle got {len(items)} items, exactly uav1.waypoints of reform export",
              got and got[0][0] == MissionRawServerResult.SUCCESS and len(items) == len(exported)
              and all(same_item(a, b) for a, b in zip(exported, items)), got[:1])
    finally:
        vehicle.destroy()


def main():
    reform = sys.argv[1] if len(sys.argv) > 1 else os.path.join(ROOT, "target", "debug", "reform")
    import mavsdk

    check(f"mavsdk {mavsdk.__version__} (native C++ MAVSDK)", mavsdk.__version__ == "4.1.0", mavsdk.__version__)
    # MAVSDK's debug and info lines stay out of the report; its warnings and errors print.
    mavsdk.log_subscribe(lambda level, *_: level < mavsdk.LogLevel.WARN)
    out = tempfile.mkdtemp(prefix="reform-mavsdk-")
    plan_path = os.path.join(out, "plan.json")
    r = subprocess.run([reform, "plan", "--json"], capture_output=True, text=True, timeout=120)
    check("reform plan --json (the paper's case)", r.returncode == 0, r.stderr)
    with open(plan_path, "w") as f:
        f.write(r.stdout)
    home = ",".join(str(v) for v in SITL_HOME)
    for fmt in ["wpl", "geojson"]:
        e = subprocess.run([reform, "export", plan_path, "--home", home, "--format", fmt, "--out", out],
                           capture_output=True, text=True, timeout=120)
        check(f"reform export --format {fmt}", e.returncode == 0, e.stderr)
    with open(os.path.join(out, "plan.geojson")) as f:
        geojson = json.load(f)

    # serve-sim with its defaults: SITL home, the simulator flying the plan.
    server = subprocess.Popen([reform, "mavlink", "serve-sim", plan_path, "--base-port", "0",
                               "--speed-up", str(SPEED_UP), "--duration-s", "60"],
                              stdout=subprocess.PIPE, text=True)
    try:
        served = []
        n_vehicles = sum(f["geometry"]["type"] == "LineString" for f in geojson["features"])
        for _ in range(n_vehicles):
            f = server.stdout.readline().split()
            served.append((f[0], int(f[2]), f[4], int(f[5].lstrip("("))))
        # Every vehicle watched at once, while all fly their planned paths (the first
        # TELEMETRY_WATCH_S * SPEED_UP simulated seconds, before the formation time).
        watched = [Watched(mavsdk, name, sysid, addr, n, geojson) for name, sysid, addr, n in served]
        time.sleep(TELEMETRY_WATCH_S)
        try:
            for w in watched:
                if w.system is not None:
                    check_telemetry(w)
            for w in watched:
                if w.system is not None:
                    check_mission_and_params(w, out)
        finally:
            for w in watched:
                w.close()
    finally:
        server.terminate()  # SIGTERM: serve-sim prints its counts and exits 0
        try:
            sout, _ = server.communicate(timeout=10)
        except subprocess.TimeoutExpired:
            server.kill()
            sout, _ = server.communicate()
    check_upload_to_mavsdk_vehicle(mavsdk, reform, plan_path, out)
    check("serve-sim ends on SIGTERM with its counts (exit 0)",
          server.returncode == 0 and sout.count('"uploads_accepted":1') == len(served),
          (server.returncode, sout))

    passed = sum(ok for _, ok in results)
    failed = len(results) - passed
    print(f"{passed} passed, {failed} failed")
    return 0 if failed == 0 else 1


if __name__ == "__main__":
    sys.exit(main())

#!/usr/bin/env python3
"""reform's bridge to JSBSim: flies one JSBSim aircraft per vehicle, stepped by reform.

  python3 bridge.py AIRCRAFT_ROOT [AIRCRAFT_NAME]

AIRCRAFT_ROOT holds aircraft/NAME/NAME.xml (default NAME: reform_aerosonde). The protocol is one
line per request on stdin and one line per answer on stdout, numbers as decimal text, in
reform's local frame (x east, y north, metres; headings in radians counter-clockwise from
east):

  init DT_FDM N x y alt_m heading_rad airspeed_mps wind_x wind_y  (5 numbers per vehicle, then the wind)
      -> "ready" | "error MESSAGE"
  step DT wind_x wind_y  bank_rad airspeed_mps alt_m  (3 commands per vehicle)
      -> "state" then 8 numbers per vehicle:
         x y alt_m ground_vx ground_vy airspeed_mps bank_rad yaw_rad
      (bank positive for a left turn, as in reform; JSBSim's roll is positive right wing down)

The inner loops (roll, altitude/pitch, airspeed and sideslip holds) are the aircraft's own
JSBSim system; reform commands bank, airspeed and altitude. The wind (mean plus reform's
seeded gusts) is JSBSim's atmosphere input, uniform for all vehicles. Positions come from
JSBSim's geodetic latitude and longitude about a reference point on the equator, turned into
metres by the WGS84 meridian and prime-vertical radii at the reference altitude (exact to
better than 1e-7 of the distance over a few kilometres). End of input ends the bridge.

A missing `jsbsim` module is reported as "error jsbsim-missing ..." and exit code 3.
"""
import math
import os
import sys

FT = 0.3048
# WGS84 radii at the equator: meridian a (1 - e^2), prime vertical a.
A_M = 6378137.0
E2 = 6.69437999014e-3
MERIDIAN_M = A_M * (1.0 - E2)
PRIME_VERTICAL_M = A_M


# JSBSim's C++ side prints banners and load reports on the process's standard output; the
# protocol gets its own copy of that descriptor and the C++ output goes to /dev/null.
PROTOCOL = os.fdopen(os.dup(1), "w")
os.dup2(os.open(os.devnull, os.O_WRONLY), 1)
sys.stdout = open(os.devnull, "w")  # the jsbsim module may print through Python too


def answer(line):
    PROTOCOL.write(line + "\n")
    PROTOCOL.flush()


def fail(msg, code=1):
    answer("error " + msg)
    sys.exit(code)


try:
    import jsbsim
except ImportError as e:
    fail(f"jsbsim-missing: the Python module 'jsbsim' is not installed ({e}); "
         "install it with: python3 -m pip install jsbsim==1.3.3", 3)


def trim_alpha_rad(mass_kg, v_mps, rho):
    """The airframe's level-flight angle of attack at v (its trim equations, see the XML)."""
    cl = mass_kg * 9.80665 / (0.5 * rho * v_mps * v_mps * 0.55)
    return max(-0.1, min(0.35, (cl - 0.2968336) / 3.7236))


class Fleet:
    def __init__(self, root, name, dt, vehicles, wind_x, wind_y):
        self.dt = dt
        self.fdms = []
        self.h_ref = vehicles[0][2] if vehicles else 0.0
        for (x, y, alt, heading, v) in vehicles:
            fdm = jsbsim.FGFDMExec(root, None)
            fdm.set_debug_level(0)
            fdm.disable_output()
            if not fdm.load_model(name):
                fail(f"JSBSim cannot load aircraft {name!r} from {root}")
            fdm.set_dt(dt)
            fdm["ic/lat-geod-rad"] = y / (MERIDIAN_M + self.h_ref)
            fdm["ic/long-gc-rad"] = x / (PRIME_VERTICAL_M + self.h_ref)
            fdm["ic/h-sl-ft"] = alt / FT
            fdm["ic/terrain-elevation-ft"] = 0.0
            fdm["ic/vw-north-fps"] = wind_y / FT
            fdm["ic/vw-east-fps"] = wind_x / FT
            fdm["ic/vw-down-fps"] = 0.0
            fdm["ic/psi-true-rad"] = (math.pi / 2 - heading) % (2 * math.pi)
            fdm["ic/vt-fps"] = v / FT
            fdm["ic/gamma-rad"] = 0.0
            fdm["ic/phi-rad"] = 0.0
            fdm["ic/beta-rad"] = 0.0
            fdm["ic/alpha-rad"] = trim_alpha_rad(fdm["inertia/mass-slugs"] * 14.5939029, v, 1.2)
            fdm["atmosphere/wind-north-fps"] = wind_y / FT
            fdm["atmosphere/wind-east-fps"] = wind_x / FT
            fdm["ap/roll-cmd-rad"] = 0.0
            fdm["ap/airspeed-cmd-mps"] = v
            fdm["ap/altitude-cmd-m"] = alt
            if not fdm.run_ic():
                fail("JSBSim refused the initial conditions")
            fdm["ap/airspeed-ref-mps"] = v
            self.fdms.append(fdm)

    def step(self, dt, wind_x, wind_y, commands):
        n = max(1, int(round(dt / self.dt)))
        out = ["state"]
        for fdm, (bank, v, alt) in zip(self.fdms, commands):
            fdm["atmosphere/wind-north-fps"] = wind_y / FT
            fdm["atmosphere/wind-east-fps"] = wind_x / FT
            fdm["ap/roll-cmd-rad"] = -bank  # JSBSim: positive right wing down
            fdm["ap/airspeed-cmd-mps"] = v
            fdm["ap/altitude-cmd-m"] = alt
            for _ in range(n):
                fdm.run()
            out.extend(self.state(fdm))
        return " ".join(out)

    def state(self, fdm):
        x = fdm["position/long-gc-rad"] * (PRIME_VERTICAL_M + self.h_ref)
        y = fdm["position/lat-geod-rad"] * (MERIDIAN_M + self.h_ref)
        return [
            repr(x), repr(y), repr(fdm["position/h-sl-meters"]),
            repr(fdm["velocities/v-east-fps"] * FT), repr(fdm["velocities/v-north-fps"] * FT),
            repr(fdm["velocities/vt-fps"] * FT), repr(-fdm["attitude/phi-rad"]),
            repr(math.pi / 2 - fdm["attitude/psi-rad"]),
        ]


def main():
    if len(sys.argv) < 2:
        fail("usage: bridge.py AIRCRAFT_ROOT [AIRCRAFT_NAME]", 2)
    root = sys.argv[1]
    name = sys.argv[2] if len(sys.argv) > 2 else "reform_aerosonde"
    if not os.path.isfile(os.path.join(root, "aircraft", name, name + ".xml")):
        fail(f"no aircraft/{name}/{name}.xml under {root}", 2)
    fleet = None
    for line in sys.stdin:
        f = line.split()
        if not f:
            continue
        try:
            if f[0] == "init":
                dt, n = float(f[1]), int(f[2])
                nums = [float(v) for v in f[3:]]
                if len(nums) != 5 * n + 2:
                    fail(f"init: expected {5 * n + 2} numbers, got {len(nums)}", 2)
                vehicles = [tuple(nums[5 * k:5 * k + 5]) for k in range(n)]
                fleet = Fleet(root, name, dt, vehicles, nums[-2], nums[-1])
                answer("ready")
            elif f[0] == "step" and fleet is not None:
                dt, wx, wy = float(f[1]), float(f[2]), float(f[3])
                nums = [float(v) for v in f[4:]]
                cmds = [tuple(nums[3 * k:3 * k + 3]) for k in range(len(nums) // 3)]
                answer(fleet.step(dt, wx, wy, cmds))
            else:
                fail(f"unexpected request {f[0]!r}", 2)
        except ValueError as e:
            fail(f"bad number in {f[0]!r}: {e}", 2)
    return 0


if __name__ == "__main__":
    sys.exit(main())

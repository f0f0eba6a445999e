#!/usr/bin/env python3
"""Proof tests of reform's JSBSim engine (`reform simulate --engine jsbsim`), run by `.ci/run`
after installing jsbsim==1.3.3 from PyPI.

  python3 scripts/jsbsim_proof.py [PATH_TO_REFORM_BINARY]

Against the airframe and bridge as they ship (adapters/jsbsim/), through the bridge's own
protocol:
1. trimmed level flight at 18 m/s holds its altitude within LEVEL_ALT_TOL_M for 60 s;
2. a commanded bank phi at airspeed v gives a steady turn of radius v^2 / (g tan phi) within
   TURN_RADIUS_TOL (circle fitted to 60 s of track after 20 s of settling), for 20 deg at
   18 m/s and for the r_min = 150 m turn at 15 and at 20 m/s;
3. the same inputs give the same states (deterministic), other inputs other states;
Through the binary:
4. the paper's case planned and flown on JSBSim in calm air meets the goals: max cross-track
   after capture < 5 m, arrival spread < 1 s, separation >= d_min;
5. in 5 m/s steady wind from 180 deg (`--wind 5,180,0`), the case planned for that wind meets
   the same goals; the calm-air plan flown in it (`--calm-plan`) is printed as it comes (no
   goal asserted: it arrives seconds apart);
6. `--compare` prints both engines side by side.

Prints one line per check and 'N passed, N failed'; exits non-zero on any failure.
"""
import json
import math
import os
import subprocess
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(HERE)
JSBSIM_DIR = os.path.join(ROOT, "adapters", "jsbsim")
G = 9.80665
LEVEL_ALT_TOL_M = 1.0  # the goal for trimmed level flight over 60 s
TURN_RADIUS_TOL = 0.05  # the goal: v^2 / (g tan phi) within 5 %
CROSS_TRACK_GOAL_M = 5.0
ARRIVAL_SPREAD_GOAL_S = 1.0
STEP_S = 0.02  # the runner's step
TIMEOUT_S = 600  # bound of any reform run (debug build on a loaded 2-core machine)

results = []


def check(name, ok, detail=""):
    results.append((name, bool(ok)))
    print(("ok   " if ok else "FAIL ") + name + ("" if ok else f": {detail}"), flush=True)


class Bridge:
    """The shipped bridge, one aircraft, at its own protocol."""

    def __init__(self, v, heading=0.0, alt=100.0):
        self.p = subprocess.Popen([sys.executable, os.path.join(JSBSIM_DIR, "bridge.py"), JSBSIM_DIR],
                                  stdin=subprocess.PIPE, stdout=subprocess.PIPE, text=True)
        answer = self.request(f"init 0.01 1 0 0 {alt} {heading} {v} 0 0")
        assert answer == "ready", answer

    def request(self, line):
        self.p.stdin.write(line + "\n")
        self.p.stdin.flush()
        return self.p.stdout.readline().strip()

    def step(self, bank, v, alt=100.0, wind=(0.0, 0.0)):
        f = self.request(f"step {STEP_S} {wind[0]} {wind[1]} {bank} {v} {alt}").split()
        assert f[0] == "state", f
        return [float(x) for x in f[1:9]]

    def close(self):
        self.p.stdin.close()
        self.p.wait(timeout=10)


def fit_circle(points):
    """Least-squares circle (Kasa) through (x, y) points: centre and radius."""
    n = len(points)
    sx = sum(x for x, _ in points) / n
    sy = sum(y for _, y in points) / n
    u = [(x - sx, y - sy) for x, y in points]
    suu = sum(a * a for a, _ in u)
    svv = sum(b * b for _, b in u)
    suv = sum(a * b for a, b in u)
    suuu = sum(a ** 3 for a, _ in u)
    svvv = sum(b ** 3 for _, b in u)
    suvv = sum(a * b * b for a, b in u)
    svuu = sum(b * a * a for a, b in u)
    det = suu * svv - suv * suv
    uc = (0.5 * (suuu + suvv) * svv - 0.5 * (svvv + svuu) * suv) / det
    vc = (0.5 * (svvv + svuu) * suu - 0.5 * (suuu + suvv) * suv) / det
    r = math.sqrt(uc * uc + vc * vc + (suu + svv) / n)
    return (uc + sx, vc + sy), r


def level_flight():
    b = Bridge(18.0)
    alts, speeds = [], []
    for _ in range(int(60 / STEP_S)):
        s = b.step(0.0, 18.0)
        alts.append(s[2])
        speeds.append(s[5])
    b.close()
    dev = max(abs(a - 100.0) for a in alts)
    check(f"level flight at 18 m/s for 60 s: altitude within {dev:.3f} m of 100 m (goal {LEVEL_ALT_TOL_M} m), "
          f"airspeed {min(speeds):.3f}-{max(speeds):.3f} m/s",
          dev < LEVEL_ALT_TOL_M and all(abs(v - 18.0) < 0.2 for v in speeds), (dev, min(speeds), max(speeds)))


def turn(v, bank_deg):
    bank = math.radians(bank_deg)
    b = Bridge(v)
    track = []
    for k in range(int(80 / STEP_S)):
        s = b.step(bank, v)
        if k * STEP_S >= 20.0:
            track.append(s)
    b.close()
    _, r = fit_circle([(s[0], s[1]) for s in track])
    ground = sum(math.hypot(s[3], s[4]) for s in track) / len(track)
    expected = ground * ground / (G * math.tan(abs(bank)))
    err = r / expected - 1.0
    check(f"bank {bank_deg:.1f} deg at {v} m/s: turn radius {r:.2f} m, v^2/(g tan phi) = {expected:.2f} m "
          f"({100 * err:+.2f} %, goal within {100 * TURN_RADIUS_TOL:.0f} %)", abs(err) < TURN_RADIUS_TOL, (r, expected))


def determinism():
    def run(wind_scale):
        b = Bridge(17.0)
        out = [b.step(0.1 * math.sin(0.05 * k), 17.0 + math.sin(0.01 * k),
                      wind=(wind_scale * math.sin(0.02 * k), wind_scale * 0.5)) for k in range(500)]
        b.close()
        return out
    a, b, c = run(2.0), run(2.0), run(2.5)
    check("the same commands and wind give the same states, other wind other states", a == b and a != c)


def reform_json(reform, args):
    r = subprocess.run([reform, "simulate", *args, "--json"], capture_output=True, text=True, timeout=TIMEOUT_S)
    try:
        return r.returncode, json.loads(r.stdout), r.stderr
    except json.JSONDecodeError:
        return r.returncode, None, r.stdout + r.stderr


def paper_case(reform):
    code, rep, err = reform_json(reform, ["--engine", "jsbsim"])
    if rep is None:
        check("reform simulate --engine jsbsim --json", False, err)
        return
    xt, spread = rep["max_cross_track_m"], rep["arrival_spread_s"]
    sep, d_min = rep["min_separation_m"], rep["thresholds"]["d_min_m"]
    check(f"paper's case on JSBSim, calm air: max cross-track after capture {xt:.3f} m (< {CROSS_TRACK_GOAL_M}), "
          f"arrival spread {spread:.3f} s (< {ARRIVAL_SPREAD_GOAL_S}), separation {sep:.2f} m (>= {d_min})",
          code == 0 and xt < CROSS_TRACK_GOAL_M and spread is not None and spread < ARRIVAL_SPREAD_GOAL_S
          and sep >= d_min and all(v["capture_time_s"] is not None for v in rep["vehicles"]), (code, rep))
    code, rep, err = reform_json(reform, ["--engine", "jsbsim", "--wind", "5,180,0"])
    if rep is None:
        check("reform simulate --engine jsbsim --wind 5,180,0 --json", False, err)
        return
    xt, spread = rep["max_cross_track_m"], rep["arrival_spread_s"]
    sep, d_min = rep["min_separation_m"], rep["thresholds"]["d_min_m"]
    check(f"paper's case planned for 5 m/s from 180 deg and flown in it on JSBSim: max cross-track after capture "
          f"{xt:.3f} m (< {CROSS_TRACK_GOAL_M}), arrival spread {spread:.3f} s (< {ARRIVAL_SPREAD_GOAL_S}), "
          f"separation {sep:.2f} m (>= {d_min})",
          code == 0 and xt < CROSS_TRACK_GOAL_M and spread is not None and spread < ARRIVAL_SPREAD_GOAL_S
          and sep >= d_min and all(v["capture_time_s"] is not None for v in rep["vehicles"]), (code, rep))
    code, rep, err = reform_json(reform, ["--engine", "jsbsim", "--wind", "5,180,0", "--calm-plan"])
    if rep is None:
        check("reform simulate --engine jsbsim --wind 5,180,0 --calm-plan --json", False, err)
        return
    print(f"     (calm-air plan in steady 5 m/s from 180 deg, as flown: max cross-track {rep['max_cross_track_m']:.3f} m, "
          f"arrival spread {rep['arrival_spread_s']} s, separation {rep['min_separation_m']:.2f} m, "
          f"success {rep['success']}: {'; '.join(rep['failures'])})", flush=True)
    check("5 m/s wind on JSBSim, calm-air plan: the report is consistent with its thresholds (exit code and success)",
          (code == 0) == rep["success"] and (rep["success"] == (not rep["failures"])), (code, rep["failures"]))


def compare(reform):
    r = subprocess.run([reform, "simulate", "--engine", "jsbsim", "--compare"], capture_output=True,
                       text=True, timeout=TIMEOUT_S)
    lines = r.stdout.splitlines()
    check("--compare prints both engines side by side",
          r.returncode == 0 and lines and lines[0].split()[-2:] == ["kinematic", "jsbsim"]
          and any(line.startswith("max cross-track m") for line in lines), r.stdout + r.stderr)


def main():
    reform = sys.argv[1] if len(sys.argv) > 1 else os.path.join(ROOT, "target", "debug", "reform")
    import jsbsim

    check(f"jsbsim {jsbsim.__version__}", jsbsim.__version__ == "1.3.3", jsbsim.__version__)
    level_flight()
    turn(18.0, 20.0)
    turn(15.0, math.degrees(math.atan(15.0 ** 2 / (G * 150.0))))
    turn(20.0, -math.degrees(math.atan(20.0 ** 2 / (G * 150.0))))
    determinism()
    paper_case(reform)
    compare(reform)
    passed = sum(ok for _, ok in results)
    failed = len(results) - passed
    print(f"{passed} passed, {failed} failed")
    return 0 if failed == 0 else 1


if __name__ == "__main__":
    sys.exit(main())

//! The 6-DOF engine: every vehicle flown by JSBSim (the flight dynamics model behind
//! ArduPilot's SITL and FlightGear) on `reform_aerosonde`, a small fixed-wing airframe built
//! from the Aerosonde data of Beard and McLain (2012), through a Python bridge process.
//!
//! Both files ship in this crate (`adapters/jsbsim/`) and are compiled into the binary: at
//! [`JsbsimFleet::start`] they are written into a temporary directory and
//! `python3 bridge.py DIR` is started (the interpreter is `$REFORM_PYTHON` when set). The
//! protocol is one text line per step each way (see `bridge.py`): reform sends the wind and
//! each vehicle's bank, airspeed and altitude commands; the bridge runs each aircraft's JSBSim
//! model for the step at [`FDM_STEP_S`] and answers with its position, ground velocity,
//! airspeed and bank.
//!
//! Inner loops are in the airframe's JSBSim system definition (roll, altitude through pitch,
//! airspeed and turn coordination, each trim feed-forward plus PI), so that they run at the
//! FDM's own rate, are part of the aircraft any JSBSim user can fly, and the bridge stays a
//! thin pipe; reform's guidance (L1, time keeping) is the same code as for the kinematic model.
//! The wind (mean plus the runner's seeded gusts) is JSBSim's atmosphere input, so a run is
//! deterministic for its seed.

use super::aircraft::{AircraftState, Command};
use super::dynamics::FleetDynamics;
use crate::error::AdapterError;
use reform_core::math::Vector2;
use std::fmt::Write as _;
use std::io::{BufRead, BufReader, BufWriter, Write};
use std::process::{Child, ChildStdin, ChildStdout, Command as Process, Stdio};

/// The bridge script, compiled in.
const BRIDGE_PY: &str = include_str!("../../jsbsim/bridge.py");
/// The airframe definition, compiled in.
const AIRFRAME_XML: &str = include_str!("../../jsbsim/aircraft/reform_aerosonde/reform_aerosonde.xml");
/// The airframe's name (its directory and file under `aircraft/`).
pub const AIRFRAME: &str = "reform_aerosonde";
/// JSBSim's integration step, seconds: 100 Hz, ten times faster than the airframe's fastest
/// closed loop (roll, about 8 rad/s), and a whole number of steps per runner step of 0.02 s.
pub const FDM_STEP_S: f64 = 0.01;
/// The pinned JSBSim release the bridge and the airframe are tested with.
pub const JSBSIM_VERSION: &str = "1.3.3";

/// The fleet of JSBSim aircraft behind one bridge process.
#[derive(Debug)]
pub struct JsbsimFleet {
    python: String,
    bridge: Option<Bridge>,
    altitude_m: f64,
    max_altitude_error_m: f64,
    line: String,
}

#[derive(Debug)]
struct Bridge {
    child: Child,
    input: BufWriter<ChildStdin>,
    output: BufReader<ChildStdout>,
    // Holds the bridge script and the airframe while the process runs.
    _dir: tempfile::TempDir,
}

impl Drop for Bridge {
    fn drop(&mut self) {
        // Closing stdin ends the bridge; kill it in case it is stuck, and reap it.
        let _ = self.input.flush();
        let _ = self.child.kill();
        let _ = self.child.wait();
    }
}

fn engine_error(reason: impl Into<String>) -> AdapterError {
    AdapterError::Engine {
        engine: "jsbsim",
        reason: reason.into(),
    }
}

impl Default for JsbsimFleet {
    fn default() -> Self {
        Self::new()
    }
}

impl JsbsimFleet {
    /// A fleet to be started; the interpreter is `$REFORM_PYTHON`, else `python3`.
    pub fn new() -> Self {
        JsbsimFleet {
            python: std::env::var("REFORM_PYTHON").unwrap_or_else(|_| "python3".to_string()),
            bridge: None,
            altitude_m: 0.0,
            max_altitude_error_m: 0.0,
            line: String::new(),
        }
    }

    /// The largest distance from the commanded altitude over the run so far, metres.
    pub fn max_altitude_error_m(&self) -> f64 {
        self.max_altitude_error_m
    }

    fn spawn(&self) -> Result<Bridge, AdapterError> {
        let dir = tempfile::Builder::new()
            .prefix("reform-jsbsim-")
            .tempdir()
            .map_err(|e| engine_error(format!("cannot create a directory for the bridge: {e}")))?;
        let aircraft = dir.path().join("aircraft").join(AIRFRAME);
        let write = |path: std::path::PathBuf, text: &str| {
            std::fs::write(&path, text).map_err(|e| engine_error(format!("writing {}: {e}", path.display())))
        };
        std::fs::create_dir_all(&aircraft)
            .map_err(|e| engine_error(format!("creating {}: {e}", aircraft.display())))?;
        write(aircraft.join(format!("{AIRFRAME}.xml")), AIRFRAME_XML)?;
        write(dir.path().join("bridge.py"), BRIDGE_PY)?;
        let mut child = Process::new(&self.python)
            .arg(dir.path().join("bridge.py"))
            .arg(dir.path())
            .arg(AIRFRAME)
            .stdin(Stdio::piped())
            .stdout(Stdio::piped())
            .stderr(Stdio::inherit())
            .spawn()
            .map_err(|e| {
                engine_error(format!(
                    "cannot start the Python interpreter {:?} ({e}); install Python 3 and then \
                     `python3 -m pip install jsbsim=={JSBSIM_VERSION}`, or name the interpreter \
                     in REFORM_PYTHON",
                    self.python
                ))
            })?;
        let (Some(input), Some(output)) = (child.stdin.take(), child.stdout.take()) else {
            let _ = child.kill();
            let _ = child.wait();
            return Err(engine_error("the bridge's pipes are missing"));
        };
        Ok(Bridge {
            child,
            input: BufWriter::new(input),
            output: BufReader::new(output),
            _dir: dir,
        })
    }

    /// Sends the request in `self.line` and reads the answer into `self.line`.
    fn exchange(&mut self) -> Result<(), AdapterError> {
        let bridge = self.bridge.as_mut().ok_or_else(|| engine_error("not started"))?;
        let sent = bridge
            .input
            .write_all(self.line.as_bytes())
            .and_then(|()| bridge.input.flush());
        self.line.clear();
        let read = bridge.output.read_line(&mut self.line);
        match (sent, read) {
            (_, Ok(n)) if n > 0 => {}
            _ => {
                let status = bridge.child.try_wait().ok().flatten();
                return Err(engine_error(format!(
                    "the bridge stopped answering (exit status {})",
                    status.map_or("unknown".to_string(), |s| s.to_string())
                )));
            }
        }
        if let Some(reason) = self.line.trim_end().strip_prefix("error ") {
            let reason = reason.to_string();
            self.bridge = None;
            return Err(engine_error(reason));
        }
        Ok(())
    }
}

impl FleetDynamics for JsbsimFleet {
    fn name(&self) -> &'static str {
        "jsbsim"
    }

    fn start(
        &mut self,
        states: &[AircraftState],
        wind_mps: Vector2,
        altitude_m: f64,
    ) -> Result<(), AdapterError> {
        AdapterError::check_positive("jsbsim.altitude_m", altitude_m)?;
        self.bridge = Some(self.spawn()?);
        self.altitude_m = altitude_m;
        self.max_altitude_error_m = 0.0;
        self.line.clear();
        let _ = write!(self.line, "init {FDM_STEP_S} {}", states.len());
        for s in states {
            let _ = write!(
                self.line,
                " {} {} {} {} {}",
                s.x_m, s.y_m, altitude_m, s.heading_rad, s.airspeed_mps
            );
        }
        let _ = writeln!(self.line, " {} {}", wind_mps.x, wind_mps.y);
        self.exchange()?;
        if self.line.trim_end() != "ready" {
            return Err(engine_error(format!(
                "unexpected answer to init: {:?}",
                self.line.trim_end()
            )));
        }
        Ok(())
    }

    fn step(
        &mut self,
        states: &mut [AircraftState],
        commands: &[Command],
        wind_mps: Vector2,
        dt_s: f64,
    ) -> Result<(), AdapterError> {
        self.line.clear();
        let _ = write!(self.line, "step {dt_s} {} {}", wind_mps.x, wind_mps.y);
        for c in commands {
            let _ = write!(
                self.line,
                " {} {} {}",
                c.bank_rad, c.airspeed_mps, self.altitude_m
            );
        }
        self.line.push('\n');
        self.exchange()?;
        let mut fields = self.line.split_ascii_whitespace();
        if fields.next() != Some("state") {
            return Err(engine_error(format!(
                "unexpected answer to step: {:?}",
                self.line.trim_end()
            )));
        }
        let numbers: Result<Vec<f64>, _> = fields.map(str::parse::<f64>).collect();
        let numbers = numbers.map_err(|e| engine_error(format!("a state is not a number: {e}")))?;
        if numbers.len() != 8 * states.len() {
            return Err(engine_error(format!(
                "{} state numbers for {} vehicles, expected {}",
                numbers.len(),
                states.len(),
                8 * states.len()
            )));
        }
        for (s, v) in states.iter_mut().zip(numbers.chunks_exact(8)) {
            let [x, y, alt, vgx, vgy, _airspeed_3d, bank, _yaw] =
                [v[0], v[1], v[2], v[3], v[4], v[5], v[6], v[7]];
            if !v.iter().all(|x| x.is_finite()) {
                return Err(engine_error(format!(
                    "the aircraft left the flight envelope: {v:?}"
                )));
            }
            // The runner's state is the horizontal air-relative velocity (heading and speed)
            // that, with the wind, gives JSBSim's ground velocity.
            let air = Vector2::new(vgx - wind_mps.x, vgy - wind_mps.y);
            *s = AircraftState {
                x_m: x,
                y_m: y,
                heading_rad: reform_core::angle::normalize(air.y.atan2(air.x)),
                bank_rad: bank,
                airspeed_mps: air.norm(),
            };
            self.max_altitude_error_m = self.max_altitude_error_m.max((alt - self.altitude_m).abs());
        }
        Ok(())
    }
}

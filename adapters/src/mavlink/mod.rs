//! Live MAVLink: codec, transports, mission upload client and simulated vehicle endpoints.

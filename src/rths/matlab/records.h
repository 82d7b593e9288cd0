// rths matlab: records read from MATLAB .mat files by variable name (docs/matlab.md).
//
// Ground motions ([excitation] format = "mat"): the variable `variable` holds the acceleration,
//   - an N×2 matrix [t a] (time in s, acceleration), or
//   - a vector (N×1 or 1×N) a, with the time step dt (> 0, s) or a time vector `time_variable`
//     of the same length (strictly increasing; shifted so that the first sample is t = 0);
//   a_k = scale · u · r_k with u = 9.80665 m/s² per g (units = g) or 1 (units = m/s2), as for text
//   records (excitation/record_reader.h). Uniform spacing (to 1e-6 of a step) gives dt.
// Measured damper data (identification, identification/force_fit.h): variables for the
//   displacement (m), the force (N) and optionally the velocity (m/s; else central differences of
//   the displacement) and the coil current (A; else 0); each an N×1 vector, or an N×K matrix with
//   one record per column (the current may also be 1×K or 1×1: constant per record); the time
//   step from a scalar variable or from a uniform time vector.
// Errors are rths::ConfigErrors naming the file, the variable, the scenario key that named it,
// and what is wrong (missing: the variables present; wrong class; wrong shape, e.g. "expected an
// N×2 [t a] or an N×1 with dt").
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "rths/excitation/record_reader.h"
#include "rths/identification/force_fit.h"

namespace rths::matlab {

struct MatGroundMotionSpec {
  std::string path;                         // resolved file
  std::string variable = "ag";              // acceleration (or [t a])
  std::string time_variable;                // "" : none
  double dt = 0.0;                          // s; 0 : not given
  excitation::AccelUnits units = excitation::AccelUnits::kG;
  double scale = 1.0;
  std::string key_prefix = "excitation";    // for messages: "<prefix>.variable", "<prefix>.dt"
};

excitation::GroundMotion ReadGroundMotionMat(const MatGroundMotionSpec& spec);

struct MeasuredDamperSpec {
  std::string path;
  std::string displacement = "x";  // m
  std::string velocity;            // m/s; "" : central differences of the displacement
  std::string force = "F";         // N
  std::string current;             // A; "" : 0
  std::string time_variable;       // s; "" : use dt or dt_variable
  std::string dt_variable;         // a scalar variable holding dt (s)
  double dt = 0.0;                 // s; 0 : from time_variable / dt_variable
};

// One ForceRecord per column, named "<file stem>:<column>" (column 1-based), validated.
std::vector<identification::ForceRecord> ReadMeasuredDamperMat(const MeasuredDamperSpec& spec);

}  // namespace rths::matlab

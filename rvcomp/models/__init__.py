"""The CasADi equations of motion, built once per structure and reused for every case.

The modules:

- ``aerodynamics``: dynamic pressure, the pitch frequency (Eq. 5), the damping
  rate (Eq. B2), lift and drag;
- ``angular_motion``: the spinning axis, Eqs. 2-4 in Euler angles and in vector form;
- ``parameters``: the parameter vector every straight-path model takes, and the
  density inside the graph;
- ``straight_path``: the paper's model, the angular motion along a straight
  path, and Eq. 1;
- ``geodesy``: WGS-84 geodetic and ECEF coordinates, the ellipsoid's normal,
  J2 gravity, in CasADi;
- ``earth``: the Earth models of the 3-D trajectory (flat, spherical, WGS-84):
  frames, gravity and the ground point;
- ``structure``: what a 3-D model is built for (Earth, gravity, rotation,
  atmosphere, tables, wind) and its parameter vector;
- ``trajectory_dynamics``: the entry state and the time derivatives of the 3-D model;
- ``trajectory``: the 3-D point-mass trajectory carrying the spinning axis, from
  entry to impact, as cached CasADi Functions;
- ``trim``: the body-fixed trim model of the roll-rate trade;
- ``integration``: integrator settings, the integrators they build (CVODES,
  compiled or not; DOP853), and the one translation of integrator failures
  into SolverError;
- ``jit``: machine code for CasADi Functions, compiled once per user and kept
  in the cache folder;
- ``dop853``: the explicit DOP853 method compiled with a model's right-hand
  side (no sensitivities);
- ``sensitivities``: impact points with their forward sensitivities from one
  CVODES pass (the NLP's).
"""

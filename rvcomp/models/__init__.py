"""The CasADi equations of motion, built once per structure and reused for every case.

Modules
-------
aerodynamics
    Dynamic pressure, the pitch frequency (Eq. 5), the damping rate (Eq. B2), lift and drag.
angular_motion
    The spinning axis: Eqs. 2-4 in Euler angles and in vector form.

Parameters
----------
    The parameter vector every model takes, and the density inside the graph.
straight_path
    The paper's model: the angular motion along a straight path, and Eq. 1.
earth
    Earth models of the 3-D trajectory: frames, gravity and the ground point.
trajectory
    The 3-D point-mass trajectory carrying the spinning axis, from entry to impact.
integration
    Integrator settings, the integrators they build (CVODES, compiled or not; DOP853), and
    the one translation of integrator failures into SolverError.
jit
    Machine code for CasADi Functions, compiled once per user and kept in the cache folder.
dop853
    The explicit DOP853 method compiled with a model's right-hand side (no sensitivities).
sensitivities
    Impact points with their forward sensitivities from one CVODES pass (the NLP's).
"""

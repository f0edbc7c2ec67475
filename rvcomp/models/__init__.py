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
    Integrator settings, and the one translation of CVODES failures into SolverError.
"""

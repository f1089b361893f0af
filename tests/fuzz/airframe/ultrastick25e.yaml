# UltraStick 25e small fixed-wing UAV: stand-in for the paper's low-speed UAV (refs [27], [28]),
# whose stability derivatives are not published.
#
# Source of the numbers: University of Minnesota UAV Laboratory, project UASLab/OpenFlightSim
# (MIT licence), folder Simulation/aircraft/UltraStick25e/ (mass, geometry, aerodynamic model,
# actuators), as collected in the project note shared/notes/airframe-ultrastick25e.md.
# Limits: the paper's Section IV.C (elevator and aileron +/-25 deg, rudder +/-30 deg, thrust
# +/-1.5 N about trim), not the source's +/-30 deg on every surface.
#
# Frames and units: body FRD (x forward, y right, z down) at the CG; SI units; angles in the
# file in degrees only where the key ends in _deg. Rates in the coefficients are
# non-dimensionalised as p b/2V, q c/2V, r b/2V, alphadot c/2V.
name: ultrastick25e
source: "UASLab/OpenFlightSim (MIT), Simulation/aircraft/UltraStick25e/"

mass: 1.959                # m [kg]
inertia:                   # body FRD [kg m^2]; ixz = integral(x z dm), tensor element -ixz
  ixx: 0.07151
  iyy: 0.08636
  izz: 0.15364
  ixz: -0.014
geometry:
  wing_area: 0.3097        # S [m^2]
  span: 1.27               # b [m]
  chord: 0.25              # mean chord c [m]
environment:
  air_density: 1.225       # rho [kg/m^3]
  gravity: 9.80665         # g [m/s^2]
propulsion:
  thrust_offset_z: 0.046   # thrust line below the CG (body +z) [m]; thrust acts along body x

aero:
  lift:    {cl0: 0.1068, cl_alpha: 4.58, cl_alphadot: 1.9724, cl_q: 6.1639, cl_de: 0.0983}
  drag:    {cd0: 0.0434, cd_k: 0.0814934, cd_cl_min: 0.23}   # CD = cd0 + cd_k (CL - cd_cl_min)^2
  pitch:   {cm0: -0.0278, cm_alpha: -0.7230, cm_q: -13.5664, cm_de: -0.8488}
  side:    {cy_beta: -0.4889, cy_p: -0.0375, cy_r: 0.15, cy_dr: 0.1913}
  roll:    {cl_beta: -0.0545, cl_p: -0.4496, cl_r: 0.1086, cl_da: 0.0823}
  yaw:     {cn_beta: 0.0723, cn_p: 0.1180, cn_r: -0.1833, cn_dr: -0.1811}

actuators:                 # first-order lags [rad/s]; limits of the paper
  elevator: {bandwidth: 33.0, limit_deg: 25.0}   # absolute deflection [deg]
  aileron:  {bandwidth: 33.0, limit_deg: 25.0}
  rudder:   {bandwidth: 33.0, limit_deg: 30.0}
  thrust:   {bandwidth: 33.0, limit: 1.5}        # offset about trim thrust [N]; the source lists
                                                 # no motor lag: the surfaces' 33 rad/s is used

trim:
  speed: 11.3              # V_trim [m/s] (paper Sec. IV.A)

# The tracking poles (speed, heading, integrators) sit near 2 rad/s: the guidance field closes
# an outer position loop of about C_h = 1 rad/s around them; with them near 1 rad/s (tried first)
# the Table 2 run settled too slowly in phase C and the minimum separation fell to 1.95 m. Faster
# ones (e.g. integrators at -1.8/-1.4 with a -2 +/- 1i speed pair) need more than the +/-1.5 N
# of thrust at the start of the run.
controller:                # closed-loop poles of Eq. (29)-(31), [re, im] in rad/s; a complex
                           # pole is given once, its conjugate is added
  longitudinal_poles:      # 8: u, w, q, theta, delta_e, delta_t + 2 integrators (u, theta)
    - [-30.0, 0.0]         # elevator lag (open loop -33)
    - [-36.0, 0.0]         # thrust lag (open loop -33)
    - [-6.0, 4.0]          # short-period-like pair
    - [-2.5, 1.5]          # speed / phugoid-like pair
    - [-2.0, 0.0]          # integrators
    - [-1.5, 0.0]
  lateral_poles:           # 9: v, p, r, phi, psi, delta_a, delta_r + 2 integrators (v, psi)
    - [-30.0, 0.0]         # aileron lag
    - [-36.0, 0.0]         # rudder lag
    - [-8.0, 0.0]          # roll subsidence
    - [-3.0, 2.5]          # Dutch-roll-like pair
    - [-2.5, 1.2]          # heading pair
    - [-2.0, 0.0]          # integrators
    - [-1.5, 0.0]

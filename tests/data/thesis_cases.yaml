# Reference values of the thesis premo is built on ("Precision and Mobility Analysis for
# Microrobot Design and Control"), as the tests use them; the project keeps its own copy.
# Facts and figures only: the inputs of each case as the thesis states them (tables, example
# geometries, drives) and the results it reports, with the section, table or figure they
# come from. Where the thesis text has an obvious typo it is noted under `note`. Units are
# stated per case.
#
# Reported numbers come from MATLAB/INTLAB on an Intel i5 2.67 GHz (2013); they are
# anchors to beat, not values to hard-code.

interval_basics:            # section 3.1
  sqr_dependency:
    x: [-1, 2]
    naive_product: [-2, 4]  # [x]*[x]
    tight_square: [0, 4]    # the set image of x^2; a good sqr() must return this
    note: "the thesis prints [1,4] for the set image; the true set image of x^2 over [-1,2] is [0,4]"

forward:
  revolute_angle_error:     # section 5.1, figs 5.2-5.3
    units: {length: unit, angle: deg}
    joint: {type: revolute, axis: [0, 0, 1], point: [0, 0, 0]}
    link_tip_at_zero: [1, 0, 0]
    nominal_angles: [10, 20, 30, 40, 50, 60, 70, 80, 90]
    angle_error: 2          # +/- deg
    monte_carlo_samples_per_case: 5
  two_link_length_error:    # section 5.1, figs 5.4-5.5
    units: {length: unit, angle: deg}
    link_lengths: [1, 1]
    length_error_percent: 4
    joint2_steps_deg: 20
  uncertain_axis_tilt:      # section 5.2, fig 5.6
    units: {length: unit, angle: deg}
    axis_tilt_about_x_and_y: 8   # up to +/- deg
    nominal_angles: [10, 20, 30, 40, 50, 60, 70, 80, 90]
  refinement_comparison:    # section 5.2, fig 5.7: 5 subdivisions per uncertain parameter
    subdivisions_per_parameter: 5
  microassembly_5dof:       # section 5.3, table 5.1 (only stages 1-3, PPR, are analysed)
    units: {length: mm, angle: rad}
    joints:
      - {type: prismatic, axis: [[0.999999, 1.0], [-0.001, 0.001], [-0.001, 0.001]], value_error: 0.001}
      - {type: prismatic, axis: [[-0.001, 0.001], [0.999999, 1.0], [-0.001, 0.001]], value_error: 0.001}
      - {type: revolute,  axis: [[-0.001, 0.001], [-0.001, 0.001], [0.999999, 1.0]],
         point: [[-0.01, 0.01], [-0.01, 0.01], [0.0, 0.0]], value_error: 0.001}
      - {type: prismatic, axis: [[-0.001, 0.001], [-0.001, 0.001], [0.999999, 1.0]], value_error: 0.001}
      - {type: revolute,  axis: [[0.999999, 1.0], [-0.001, 0.001], [-0.001, 0.001]],
         point: [0, [-0.02, 0.02], [-0.02, 0.02]], value_error: 0.001}
    note: "table 5.1 prints the joint displacement error as [-10^-3, 10^3]; read [-1e-3, 1e-3]"
    pick_move: {stage3_rotation_deg: 90, linear_stage_moves_mm: [10, 10]}
    reported:
      peg_in_plane_error_bound_mm: 0.084
      peg_volumetric_error_mm3: 0.0004
      hole_tilt_bound_about_x_and_y_mrad: 4.2
      hole_tilt_bound_about_z_mrad: 2.2
      hole_volumetric_orientation_error_mrad3: 16
      volume_reduction_theta_split_in_3: 0.36
      volume_reduction_omega3_split_in_9: 0.32
      intlab_ms_per_interval_fk: 17.6
      matlab_ms_per_point_fk: 1.8
      intlab_ms_for_27_refinements: 470
  screw_joint_methods:      # section 5.4, table 5.3: closed form (method 1) vs interval expm (method 2)
    units: {length: unit, angle: deg}
    omega: [[-0.01, 0.01], [-0.01, 0.01], 1]
    q: [[-0.01, 0.01], [-0.01, 0.01], [-0.01, 0.01]]
    p0: [1, 0, 0]
    pitch: [-0.01, 0.01]
    nominal_angles: [10, 20, 30, 40, 50, 60, 70, 80, 90]
    method2: {taylor_order_k: 5, squarings_alpha: 5}
    reported:
      method1_tighter: true
      intlab_ms_method1: 5.4
      intlab_ms_method2: 6.3
      matlab_ms_per_point_sample: 1.74
      monte_carlo_samples: 125
  fixture_stackup:          # section 5.5, tables 5.4-5.5, equation 5.5
    units: {length: mm, angle: deg}
    formulas: "d_max = (r_h - r_s) + delta_t ; theta_max = 2 asin(d_max / l); error transform = Trans([d]) * Rot([theta] about z through q)"
    mates:
      - {name: base plate / table, hole_diameter: 6.80, screw_diameter: 6.33, thread_tol: 0.15, span_l: 152.40, q: [1.731, 1.221, 0.0]}
      - {name: x-axis / y-axis,    hole_diameter: 3.60, screw_diameter: 3.00, thread_tol: 0.10, span_l: 89.10,  q: [1.731, 0.121, 0.0]}
      - {name: plate-b / plate-a,  hole_diameter: 6.87, screw_diameter: 6.33, thread_tol: 0.15, span_l: 113.59, q: [0.231, 0.121, 0.0]}
    reported_error_intervals:   # table 5.5 prints single numbers; they are the +/- half widths
      - {d: 0.39, theta_deg: 0.292}
      - {d: 0.40, theta_deg: 0.511}
      - {d: 0.42, theta_deg: 0.427}
    end_effector_mean_point: [3.82, 3.11, 0]
    reported_total_transform:
      rotation_diag: [0.9997, 1.0002]
      rotation_offdiag: [-0.0215, 0.0215]
      translation_x: [-1.2262, 1.2263]
      translation_y: [-1.2439, 1.2439]
    reported_position_bound: {x: [2.53, 5.12], y: [1.79, 4.44], z: [0, 0]}
    reported_angular_deviation_deg: 2      # about, from fig 5.21(b)
    experiment: {disassembly_reassembly_trials: 75, camera_resolution_um: 4}
    intlab_ms: 11
    matlab_ms_per_sample: 0.66

inverse:
  two_link_sivia:           # section 6.3.1, table 6.1, figs 6.2-6.4
    units: {length: unit, angle: rad}
    link_lengths: [1, 1]
    length_error: 0.001      # +/-
    theta1_search: [0, 1.5707963267948966]
    theta2_search: [-1.5707963267948966, 1.5707963267948966]
    target: {x: [1.39, 1.41], y: [1.19, 1.21]}
    runs:
      - {epsilon: "pi/1800", reported_boxes: 7018,  largest_inner_box_AB: ["pi/900", "pi/450"],   joint_resolution_deg: [0.05, 0.1]}
      - {epsilon: "pi/3600", reported_boxes: 57590, largest_inner_box_AB: ["7*pi/3600", "pi/400"], joint_resolution_deg: [0.0875, 0.1125]}
    resolution_rule: "delta_theta_i* = (side of the largest box inside the inner paving) / 4"
  ppr_tolerance_allocation: # section 6.3.2, eq 6.8-6.10
    units: {length: mm, angle: deg}
    model: "T(d_x [v_x]) T(d_y [v_y]) Rot(z, theta about [q]) p_i ; v_x = (1, dv_y, 0), v_y = (dv_x, 1, 0), q = (dq, dq, 0)"
    initial_point: [10, 0, 0]
    final_joint_values: {d_x: 200, d_y: 400, theta_deg: 45}
    max_deviation_um: 30
    reported_largest_box_um: [60, 140, 13]
    reported_allocation: {dv_x: "+/-30e-6", dv_y: "+/-70e-6", dq_um: "+/-6.5"}
    note: "the thesis writes the axis misalignments in um; they are dimensionless direction components of order 1e-6 per unit"
  puma560_encoder_synthesis: # section 6.3.3, tables 6.2-6.3
    units: {length: mm, angle: rad}
    joints:   # zero-reference position, space frame
      - {omega: [0, 0, 1],  q: [0, 0, 0]}
      - {omega: [-1, 0, 0], q: [-149.09, 0, 0]}
      - {omega: [-1, 0, 0], q: [-149.09, 431.85, 0]}
      - {omega: [0, 0, 1],  q: [-149.09, 411.52, 433]}
      - {omega: [-1, 0, 0], q: [-149.09, 411.52, 433]}
      - {omega: [0, 0, 1],  q: [-149.09, 411.52, 433]}
    tool_point_at_zero: [-149.09, 411.52, 433]   # wrist centre: only joints 1-3 move it
    accuracy_um: 100
    configurations: "theta1 in {0, -pi/4, -pi/2} x theta2 in {-pi/4, 0, pi/4} x theta3 in {pi/2, 3pi/4, pi} (27, numbered theta1-major as in table 6.3)"
    reported_allowed_error_mrad:   # table 6.3: (delta_theta1, delta_theta2, delta_theta3) per configuration number
      1: [0.0873, 0.0873, 0.0873]
      2: [0.0873, 0.0873, 0.0436]
      4: [0.0873, 0.0873, 0.1745]
      11: [0.0436, 0.0873, 0.0436]
      20: [0.0873, 0.0873, 0.0436]
      22: [0.0873, 0.0873, 0.1745]
      others: [0.0873, 0.0873, 0.0873]
    reported_resolution_rule: "sensor resolution = 2 * delta_theta; e.g. 0.01 deg -> 35986 counts per revolution"

microagent:
  constants:                # table 7.5
    youngs_modulus_polysi_Pa: 169.0e9
    thickness_m: 1.5e-6
    beam_length_m: 200.0e-6
    ambient_K: 300
    si_specific_heat_J_per_kgK: 700
    air_conductivity_W_per_mK: 0.026
    si_conductivity_W_per_mK: 130
    si_reflectivity: 0.3
    si_absorption_per_m: 1.0e5
    si_thermal_expansion_per_K: 2.6e-6
    surface_inclination_rad: 0.0375
    initial_bending_angle_rad: 0.0175
    si_density_kg_per_m3: 2330
    note: "table 7.5 prints E as 169 x 109; read 169e9"
  photothermal:             # section 7.5.3
    beer_law_example: {wavelength_nm: 800, irradiance_W_per_m2: 1.0e6, reflectivity: 0.3, absorption_per_m: 1.0e5}
    reported_95_percent_depth_um: 30
    biot_example: {air_gap_um: 5, thickness_um: 10, reported_biot: 4.0e-4}
  reported_behaviour:       # section 7.5.5
    base_drive: {period_ms: 2, duty: 0.5, irradiance_W_per_mm2: 0.4}
    velocity_vs_frequency: "band-pass; peak near 1100 Hz for the thesis geometry"
    velocity_vs_duty: "peak near 50 % duty; falls off either side"
    velocity_vs_power: "rises with power; limited by the material's maximum temperature"
    asymmetric_design: {right_side_h_reduction: 0.10, gold_coated: frame-left}
    angular_velocity_crossover_Hz: 1202
    forward_speed_order: "mm/s"
    motion: "nonholonomic: forward speed and turn rate coupled; no backward motion"
  laser_experiment:         # section 7.4, fig 7.20: large DRIE chevron actuator
    laser: {wavelength_nm: 810, spot_mm: 1, max_W: 12}
    pulse_period_s: 1
    duty_on_times_ms: [3, 400]
    max_tip_deflection_um: 46.7
    saturation_on_time_ms: 50
    steady_state_ms: 100
    time_constant_ms: 20
  actuator_designs:         # section 7.3, table 7.3 (SUGAR, MUMPs-scale)
    bimorph: {w_anchor_um: 20, l_short_um: 100, l_thick_um: 140, w_thick_um: 11, l_leg_um: 260, w_thin_um: 4, w_gap_um: 2, T_low: "T_high / 4"}
    chevron: {w_anchor_um: 20, angle_zero_deg: 1, l_beam_um: 140, w_gap_um: 2.5}
    reported:
      best_hot_beam_width_um: 11
      best_short_beam_length_um: 100
      smaller_gap_more_deflection: true
      chevron_best_initial_angle_deg: 1
      chevron_force_linear_in_temperature: true
      chevron_force_grows_with_beam_count: true
      chevron_force_much_higher_than_bimorph: true
  vibration_leg_modes_Hz: [18284, 20521]   # section 7.7.1, serpentine leg (geometry in a figure only)
  vibration_peaks_Hz: {both_motions: 3700, mostly_rotation: 10300}
  magnetic_agent:           # section 7.7.2
    agent: {shape: cube, side_um: 500, material: NdFeB}
    driver: {shape: cylinder, diameter_mm: 1.5, height_mm: 1.0, material: NdFeB}
  nist_challenge:           # appendix E
    max_agent_dimension_um: 500
    arena_field_mm: 4
    mobility_event: "figure-8 course through gates 1-4, fastest time"
    assembly_event: "push triangular parts into a narrow channel"

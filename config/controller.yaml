# controller_node and estimator_node share these (the estimator runs the mode that goes
# with the controller): `controller_node --ros-args --params-file config/controller.yaml`.
# Every value is the declared default (ControlOptions, test_params_files_hold_the_declared_defaults).
/**:
  ros__parameters:
    controller: rmfc           # a registered law (`rmfc list controllers`)
    estimator_mode: default    # default | aligned | literal (rmfc) | mfc | mfc_literal (mfc)
    scenario: basic            # whose model error the controller's nominal model has
    vehicle: ardrone           # whose nominal model (config/vehicles/<name>.yaml or a path)
    gains_file: ""             # empty = config/gains/<controller>.yaml
    window_position: 31        # differentiator samples, position rows (odd)
    window_attitude: 11        # differentiator samples, attitude rows (odd)
    feedforward: true          # chi_r'' in the position law (false = eq. 31 as printed)
    command_filter_wn: 60.0    # [rad/s] reference-angle filter, 0 = finite differences
    max_tilt: 1.0471975511965976   # [rad]
    period: 0.01               # [s]

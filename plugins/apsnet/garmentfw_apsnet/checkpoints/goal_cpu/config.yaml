seed: 0
episodes: 2
max_steps: 10
success:
  metric: coverage
  threshold: 0.95
num_workers: 2
ray_address: ''
on_diverge: ERROR
dense: false
snapshots: false
metrics:
- unfold
sim:
  name: sapien_cloth
  camera:
    width: 128
    height: 128
    height_m: 2.0
    fovy_rad: 0.6911503837897546
    offset_xy_m:
    - 0.0
    - 0.0
  view_camera:
    width: 640
    height: 480
    height_m: 2.0
    fovy_rad: 0.7853981633974483
    offset_xy_m:
    - 0.0
    - 0.0
  view_camera_eye_m:
  - 0.0
  - -1.9
  - 1.5
  view_camera_target_m:
  - 0.0
  - 0.0
  - 0.2
  rig: UR5
  arms:
    base_x_m: 0.765
    base_z_m: 0.0
    tool_length_m: 0.16
    ik_tolerance_m: 0.005
    ik_orientation_tolerance_rad: 0.1
    path_step_m: 0.02
  cloth_look:
    hue:
    - 0.0
    - 1.0
    saturation:
    - 0.4
    - 0.9
    value:
    - 0.5
    - 0.9
  table_width_m: 1.53
  table_depth_m: 1.53
  grasp_radius_m: 0.025
  pad_radius_m: 0.025
  grasp_stack_depth_m: 0.0
  reach_map_heights_m:
  - 0.03
  - 0.13
  - 0.25
  reach_margin_m: 0.03
  frame_interval_s: 0.03333333333333333
  settle_speed_m_s: 0.05
  max_speed_m_s: 3.0
  crumple: true
  solver_dt_s: null
task:
  name: crumpled
  category: long_sleeve
  split: TRAIN
  difficulty: HARD
  num_tasks: null
  resolution_m: 0.02
policy:
  name: apsnet
  transforms: apsnet
  primitives:
  - fling
  - pick_place
  fling_assignments: BOTH
  epsilon_start: 1.0
  epsilon_half_life_steps: 500.0
  epsilon_floor: 0.0
  explore: false
  checkpoint: null
  device: auto
  threads: 1
  runtime: ONNXRUNTIME
  init_seed: 0
  learning_rate: 0.001
  calibrate_heads: EXPLAINED
  preset: cpu
  coordinate_channels: false
  target_channel: true
  alpha: 0.2
  beta: 0.4
  keypoint_reward: true
  iou_reward: true
  target: PER_ENCODER
  regress: delta
  aom: true
  aom_threshold_px: 5.0
  keypoint_source: privileged
  keypoint_checkpoint: cpu
reward:
  name: cik
  alpha: 0.2
  beta: 0.4
  delta: true
  keypoint_length_m: 0.0
  clip_keypoint_term: false
  keypoint_symmetry: true
recorder:
  name: mcap
  compression: zstd
  chunk_size_bytes: 262144
  dense_rate_hz: 30.0
  particles: true
  mesh: true
  mesh_frames: false
  fsync: false
primitives:
  fling:
    name: fling
    lift_height_m: 0.7
    centre_xy_m:
    - 0.0
    - 0.0
    max_width_m: 0.5
    stretch_step_m: 0.02
    hang_s: 0.3
    taut_tension_ratio: 5.0
    taut_sag_m: 0.03
    forward_m: null
    amplitude_factor: 0.5
    backward_m: null
    backward_factor: 1.72
    place_height_m: 0.06
    lift_speed_m_s: 0.8
    swing_speed_m_s: 0.8
    lay_speed_m_s: 0.9
    settle_time_s: 1.5
    on_unreachable: FLAG
    record_frames: false
  pick_place:
    name: pick_place
    lift_height_m: 0.25
    place_offset_m: 0.005
    lift_speed_m_s: 1.0
    move_speed_m_s: 1.0
    approach_m: 0.005
    approach_speed_m_s: 0.025
    settle_time_s: 1.0
    arc_height_ratio: 0.0
    arc_segments: 8
    on_unreachable: FLAG
    record_frames: false
train:
  env_steps: 4500
  batch_size: 32
  updates_per_step: 0.5
  warmup_steps: 100
  buffer_capacity: 6000
  buffer_on_disk: false
  push_every_updates: 10
  checkpoint_every_episodes: 20
  record_share: 1.0
  data:
  - runs/data/scripted
  data_max_error_px: 3.0
  offline_updates: 1000
  resume_from: ''
  learner: ''
  tensorboard: true
  holdout_share: 0.1
  holdout_capacity: 500
  holdout_every_updates: 100
  holdout_eval_size: 128
  holdout_warmup_updates: 500
  learner_threads: 0

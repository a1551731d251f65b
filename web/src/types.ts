// The messages the server sends (docs/console.md; src/record/frame.cc FrameToJson / MapToJson).

export type Pose = [number, number, number];

export interface FrameGoalObs {
  visible: boolean;
  side: string;
  bearing: number; // rad, robot frame, anticlockwise from the heading
  width: number;
  pixels: number;
  distance: number | null; // m
  time: number;
}

export interface Decision {
  draw: number;
  chosen: number;
  action: string;
  effect: boolean; // the action did something (false: e.g. FL with no area on the left)
  level: number | null;
  competing: number;
  total_weight: number;
  status: string; // one letter per rule: n z a c C
  weights: [number, number, number][]; // [rule, weight, probability] per applicable rule
}

export interface Interim {
  kind: "none" | "heading" | "point" | string;
  heading: number; // rad, odometry frame
  point: [number, number]; // m, odometry frame
  action: string;
  set_time: number;
  speed: number;
}

export interface Frame {
  frame: number;
  t: number;
  true_pose: Pose;
  odometry: Pose;
  belief: Pose; // odometry corrected against the robot's map (the map's frame)
  objects?: Pose[]; // true poses of the scene's objects (cans, boxes, posts), in its order; absent when none
  psd: [number, number | null][];
  camera_pan: number | null;
  ticks: [number, number];
  camera: {
    time: number;
    index: number;
    pan: number;
    tilt: number;
    width: number;
    height: number;
    // A simulated camera's noise draws, and the true view and objects it was rendered from.
    noise?: { gain: number; offset: number; smear: number };
    view?: { x: number; y: number; height: number; yaw: number; tilt: number; objects: [number, number, number][] };
    edges?: boolean; // the goal-module found edges in it
  } | null;
  interest: boolean;
  goal: FrameGoalObs;
  bools: string;
  scalars: (number | null)[];
  decision: Decision;
  interim: Interim;
  command: { v: number; omega: number; camera_pan: number | null };
  status: string;
  reason: string;
  module: string; // the goal-module in control (in a plan: the current step's)
  // Live display frames only (not in recordings):
  wall_time_ms?: number;
  in_control?: InControlMsg | null;
  decisions?: DecisionMsg[];
  decisions_dropped?: number;
  collisions?: { walls: number; objects: number };
}

/** The last executed chosen rule whose action is still running (its interim goal not reached). */
export interface InControlMsg {
  rule: number;
  action: string;
  since: number; // s, simulated
  running?: boolean; // false: its action has ended (then nothing is in control)
}

/** One decision (a chosen rule, the wait rule `-` too) made since the previous display frame. */
export interface DecisionMsg {
  time: number; // s, simulated
  rule: number;
  action: string;
  executed: boolean;
}

/** The static scene (live simulation; world frame, m). */
export interface WorldMsg {
  width: number;
  height: number;
  walls: [number, number, number, number][]; // [ax, ay, bx, by]
  objects: { kind: "can" | "box" | string; x: number; y: number; phi: number; radius: number; colour: string }[];
  target?: { x: number; y: number; radius: number } | null; // where the box is to go (A2)
  start: Pose;
}

export interface MapMsg {
  // foxglove.LaserScan's own fields (the page draws from the bins below):
  timestamp: { sec: number; nsec: number }; // the frame's simulated time
  frame_id: string; // "base_link"
  pose: { position: { x: number; y: number; z: number }; orientation: { x: number; y: number; z: number; w: number } };
  frame: number;
  start_angle: number;
  end_angle: number;
  ranges: number[]; // m, 0 = nothing
  intensities: number[]; // Source: 0 none, 1 camera, 2 psd, 3 camera free, 4 psd free
  age_mm: number[];
  accessible_mm: number[];
  interest_mm: number[];
  unknown: string; // '1' = unknown
}

export interface RawImage {
  width: number;
  height: number;
  encoding: string; // rgb8 | mono8
  step: number;
  data: string; // base64
}

export interface MonitorInfo {
  name: string;
  kind: "bool" | "scalar";
  slot: number;
  unit?: string;
  description?: string;
}

export interface SupportItem {
  name: string;
  value: boolean;
}

export interface RuleInfo {
  index: number;
  action: string;
  level: number;
  weight: string;
  text: string;
  comment: string;
  support: SupportItem[];
  line?: number; // the rule's line in the table file
}

export interface ConsoleState {
  mode: "live" | "replay";
  run_mode?: "live" | "paused" | "manual" | "frozen" | "finished"; // live only
  manual: boolean;
  paused: boolean;
  frozen: boolean;
  recording: boolean;
  recorded_frames: number;
  unsaved: boolean;
  rules_file: string;
  monitors: MonitorInfo[];
  rules: RuleInfo[];
  actions: { name: string; description?: string }[];
  echo: string[];
  frame_count: number;
  qtable: unknown;
  wall_time_ms: number;
  world?: WorldMsg | null; // live simulation only
  [extra: string]: unknown;
}

export interface Timeline {
  frames: number;
  offset?: number;
  t: number[];
  status: string[];
  chosen: number[];
  weights: [number, number, number][][];
}

export type Command = { cmd: string; [field: string]: unknown };

// The robot's camera field of view and drive limits, from the /console state's "robot" (until
// it arrives: the S4Y's). The map's view wedge, the goal view and the pad use them.

export const robot = {
  hfov: (60 * Math.PI) / 180, // rad
  maxSpeed: 0.5, // m/s (the pad's full deflection)
  maxTurn: 2.5, // rad/s
};

export function setRobot(r: unknown): void {
  if (!r || typeof r !== "object") return;
  const o = r as Record<string, unknown>;
  if (typeof o.hfov === "number" && o.hfov > 0) robot.hfov = o.hfov;
  if (typeof o.max_speed === "number" && o.max_speed > 0) robot.maxSpeed = o.max_speed;
  if (typeof o.max_turn === "number" && o.max_turn > 0) robot.maxTurn = o.max_turn;
}

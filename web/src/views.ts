// The camera views: the robot's raw view (/camera, rgb8), the edge view (/edges, mono8) and the
// goal detection view (the red goal as segmented, drawn from the frame's goal observation).
import { robot } from "./robot";
import type { Frame, RawImage } from "./types";


function base64Bytes(b64: string): Uint8Array {
  const bin = atob(b64);
  const out = new Uint8Array(bin.length);
  for (let i = 0; i < bin.length; ++i) out[i] = bin.charCodeAt(i);
  return out;
}

/** Draws a foxglove.RawImage (rgb8, mono8, bgr8) on the canvas, resizing it to the image. */
export function drawRawImage(canvas: HTMLCanvasElement, img: RawImage): void {
  const { width, height } = img;
  if (!(width > 0 && height > 0)) return;
  const bytes = base64Bytes(img.data);
  if (canvas.width !== width || canvas.height !== height) {
    canvas.width = width;
    canvas.height = height;
  }
  const ctx = canvas.getContext("2d");
  if (!ctx) return;
  const out = ctx.createImageData(width, height);
  const px = out.data;
  const enc = img.encoding;
  const channels = enc === "mono8" || enc === "8UC1" ? 1 : 3;
  const step = img.step > 0 ? img.step : width * channels;
  for (let y = 0; y < height; ++y) {
    for (let x = 0; x < width; ++x) {
      const o = (y * width + x) * 4;
      const i = y * step + x * channels;
      if (channels === 1) {
        const v = bytes[i] ?? 0;
        px[o] = v;
        px[o + 1] = v;
        px[o + 2] = v;
      } else if (enc === "bgr8") {
        px[o] = bytes[i + 2] ?? 0;
        px[o + 1] = bytes[i + 1] ?? 0;
        px[o + 2] = bytes[i] ?? 0;
      } else {
        px[o] = bytes[i] ?? 0;
        px[o + 1] = bytes[i + 1] ?? 0;
        px[o + 2] = bytes[i + 2] ?? 0;
      }
      px[o + 3] = 255;
    }
  }
  ctx.putImageData(out, 0, 0);
}

/** The goal detection view: the red goal where the camera sees it (black when not visible). */
export function drawGoalView(canvas: HTMLCanvasElement, frame: Frame): void {
  const ctx = canvas.getContext("2d");
  if (!ctx) return;
  const w = canvas.width;
  const h = canvas.height;
  ctx.fillStyle = "#000";
  ctx.fillRect(0, 0, w, h);
  const g = frame.goal;
  if (!g.visible) return;
  const f = w / 2 / Math.tan(robot.hfov / 2);
  const pan = frame.camera?.pan ?? frame.camera_pan ?? 0;
  const rel = g.bearing - pan;
  const x = w / 2 - f * Math.tan(rel);
  const half = Math.max(2, f * Math.tan(Math.max(g.width, 0.01) / 2));
  const height = Math.min(h, Math.max(8, g.pixels / Math.max(1, 2 * half)));
  ctx.fillStyle = "#e01010";
  ctx.fillRect(x - half, h / 2 - height / 2, 2 * half, height);
  ctx.fillStyle = "#fff";
  ctx.font = "10px sans-serif";
  const dist = g.distance !== null && g.distance !== undefined ? ` ${g.distance.toFixed(2)} m` : "";
  ctx.fillText(`${((g.bearing * 180) / Math.PI).toFixed(0)}°${dist}`, 3, h - 4);
}

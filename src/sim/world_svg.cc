#include "sim/world_svg.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "sim/world_info.h"

namespace mbl {
namespace {

// A number for SVG: 6 significant digits (micrometres at this scale).
std::string N(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.6g", v);
  return buf;
}
std::string Q(double v) { return "\"" + N(v) + "\""; }

std::string Css(const Rgb& c) {
  return "rgb(" + std::to_string(c[0]) + "," + std::to_string(c[1]) + "," + std::to_string(c[2]) + ")";
}

std::string Escape(std::string_view s) {
  std::string out;
  for (char c : s) {
    switch (c) {
      case '&': out += "&amp;"; break;
      case '<': out += "&lt;"; break;
      case '>': out += "&gt;"; break;
      case '"': out += "&quot;"; break;
      default: out += c;
    }
  }
  return out;
}

}  // namespace

std::string WorldToSvg(const WorldModel& world, const SvgOptions& options) {
  const Bounds b = WorldBounds(world);
  const double m = options.margin, s = options.px_per_m;
  const double w_m = b.max.x - b.min.x + 2 * m, h_m = b.max.y - b.min.y + 2 * m;
  std::string svg = "<svg xmlns=\"http://www.w3.org/2000/svg\" width=" + Q(std::round(w_m * s)) +
                    " height=" + Q(std::round(h_m * s)) + " viewBox=\"0 0 " + N(w_m) + " " + N(h_m) + "\">\n";
  svg += "<title>" + Escape(world.name) + "</title>\n";
  svg += "<rect width=\"100%\" height=\"100%\" fill=\"" + Css(world.floor_colour) + "\"/>\n";
  // World coordinates from here on: metres, y up.
  svg += "<g transform=\"translate(" + N(m - b.min.x) + " " + N(h_m - m + b.min.y) + ") scale(1 -1)\">\n";
  for (const Wall& w : world.walls) {
    svg += "<line x1=" + Q(w.a.x) + " y1=" + Q(w.a.y) + " x2=" + Q(w.b.x) + " y2=" + Q(w.b.y) + " stroke=\"" +
           Css(w.colour) + "\" stroke-width=" + Q(std::max(w.thickness, 0.002)) + " stroke-linecap=\"square\"/>\n";
  }
  for (const WorldObject& o : world.objects) {
    if (IsRound(o.kind)) {
      svg += "<circle cx=" + Q(o.pose.x) + " cy=" + Q(o.pose.y) + " r=" + Q(o.radius) + " fill=\"" + Css(o.colour) +
             "\"/>\n";
    } else {
      svg += "<rect x=" + Q(o.pose.x - o.radius) + " y=" + Q(o.pose.y - o.radius) + " width=" + Q(2 * o.radius) +
             " height=" + Q(2 * o.radius) + " fill=\"" + Css(o.colour) + "\" transform=\"rotate(" +
             N(RadToDeg(o.pose.theta)) + " " + N(o.pose.x) + " " + N(o.pose.y) + ")\"/>\n";
    }
  }
  if (world.target) {  // the target zone: a green dashed ring of its radius
    svg += "<circle cx=" + Q(world.target->centre.x) + " cy=" + Q(world.target->centre.y) +
           " r=" + Q(world.target->radius) +
           " fill=\"rgba(30,170,60,0.12)\" stroke=\"rgb(30,170,60)\" stroke-width=\"0.01\" "
           "stroke-dasharray=\"0.03 0.02\"/>\n";
  }
  for (const Vec2& g : world.goals) {  // a dashed ring around each goal
    svg +=
        "<circle cx=" + Q(g.x) + " cy=" + Q(g.y) +
        " r=\"0.08\" fill=\"none\" stroke=\"rgb(255,90,90)\" stroke-width=\"0.01\" stroke-dasharray=\"0.03 0.02\"/>\n";
  }
  // The robot at its start: a disc and an arrow along its heading.
  const Pose2& p = world.start;
  const double r = world.robot.diameter / 2;
  const Vec2 base = p.ToWorld({r * 0.6, 0}), tip = p.ToWorld({r * 1.4, 0});
  const Vec2 left = p.ToWorld({r * 0.6, r * 0.35}), right = p.ToWorld({r * 0.6, -r * 0.35});
  const std::string blue = "rgb(80,160,255)";
  svg += "<circle cx=" + Q(p.x) + " cy=" + Q(p.y) + " r=" + Q(r) + " fill=\"rgba(80,160,255,0.35)\" stroke=\"" + blue +
         "\" stroke-width=\"0.008\"/>\n";
  svg += "<line x1=" + Q(p.x) + " y1=" + Q(p.y) + " x2=" + Q(base.x) + " y2=" + Q(base.y) + " stroke=\"" + blue +
         "\" stroke-width=\"0.012\"/>\n";
  svg += "<polygon points=\"" + N(tip.x) + "," + N(tip.y) + " " + N(left.x) + "," + N(left.y) + " " + N(right.x) + "," +
         N(right.y) + "\" fill=\"" + blue + "\"/>\n";
  svg += options.overlay;
  svg += "</g>\n</svg>\n";
  return svg;
}

}  // namespace mbl

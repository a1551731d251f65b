// `mbl render [SCENE] --pose X,Y,DEG [--pan DEG] [--tilt DEG] [--width W --height H --hfov DEG]
// -o FILE.png`: the robot camera's image at a pose (the simulator's renderer, sim/camera.h).

#include <filesystem>
#include <iostream>
#include <optional>

#include "app/commands.h"
#include "app/scene_args.h"
#include "core/error.h"
#include "core/png.h"
#include "sim/camera.h"

namespace mbl::app {

void AddRenderCommand(CLI::App& app) {
  auto* cmd = app.add_subcommand("render", "Render the robot camera's image at a pose as PNG");
  auto args = AddSceneArgs(*cmd);
  struct Options {
    std::string pose, out;
    std::optional<double> pan, tilt, hfov;
    std::optional<int> width, height;
  };
  auto o = std::make_shared<Options>();
  cmd->add_option("--pose", o->pose, "Robot pose X,Y,DEG (m, m, degrees anticlockwise from +x)")->required();
  cmd->add_option("--pan", o->pan, "Camera pan in degrees (anticlockwise; default: the robot's)");
  cmd->add_option("--tilt", o->tilt, "Camera tilt in degrees (negative looks down; default: the robot's)");
  cmd->add_option("--width", o->width, "Image width in pixels (default: the robot's, else 160)");
  cmd->add_option("--height", o->height, "Image height in pixels (default: the robot's, else 120)");
  cmd->add_option("--hfov", o->hfov, "Horizontal field of view in degrees (default: the robot's, else 60)");
  cmd->add_option("-o,--output", o->out, "The PNG file to write")->required();
  cmd->callback([args, o] {
    const std::vector<double> p = ParseNumberList(o->pose, 3, "--pose");
    const WorldModel world = LoadScene(*args);
    CameraSpec cam = world.robot.camera.value_or(CameraSpec{});
    const SourceLocation cli{"<command line>", 0, 0};
    if (o->width) cam.width = *o->width;
    if (o->height) cam.height = *o->height;
    if (o->hfov) cam.hfov = DegToRad(*o->hfov);
    if (cam.width < 1 || cam.width > 8192 || cam.height < 1 || cam.height > 8192)
      throw InputError(cli, "--width and --height must be 1..8192");
    if (!(cam.hfov > DegToRad(1) && cam.hfov < DegToRad(179))) throw InputError(cli, "--hfov must be 1..179 degrees");
    const double pan = o->pan ? DegToRad(*o->pan) : cam.pan;
    const double tilt = o->tilt ? DegToRad(*o->tilt) : cam.tilt;
    if (!(std::abs(tilt) < DegToRad(89))) throw InputError(cli, "--tilt must be within -89..89 degrees");
    const std::string ext = std::filesystem::path(o->out).extension().string();
    if (ext != ".png" && ext != ".PNG")
      throw InputError(cli, "-o must name a .png file (PNG is the only format written)");
    const Pose2 pose{p[0], p[1], DegToRad(p[2])};
    const RayCaster caster(world.walls);
    CameraRenderer renderer(cam);
    Image image;
    renderer.Render(caster, world.objects, ViewFromRobot(cam, pose, pan, tilt), world.floor_colour, image);
    WritePngFile(o->out, {image.rgb.data(), image.width, image.height, 3, 0});
    std::cout << "wrote " << o->out << " (" << image.width << "x" << image.height << ")\n";
  });
}

}  // namespace mbl::app

#pragma once
// Loading scenes: EyeSim `.sim` scenes, `.wld` worlds, `.maz` mazes, micromouse `.txt` mazes,
// or the built-in default scene. Throws mbl::InputError (file:line:column) on bad input.
//
// Coordinates (as EyeSim): metres in MBL (millimetres in the files), x to the right, y up,
// headings anticlockwise from +x. A `.maz` or micromouse file's first line is the top (largest
// y) row; its bottom-left corner is the origin. Walls are centred on their segment;
// thickness, height and colour default to Wall{} (10 mm, 100 mm, light grey) where a file gives
// none (only `.wld` lines can). Scenes without a `.sim` robot get the built-in S4Y robot.
#include <functional>
#include <optional>
#include <string>
#include <string_view>

#include "sim/world.h"

namespace mbl {

struct SceneOptions {
  double cell_size = 0.36;   ///< m, micromouse cell size (`--cell-size`)
  std::string sim_root;      ///< directory that `%sim%` in .sim paths maps to ("" = the .sim's own directory)
  std::optional<Vec2> goal;  ///< m, extra goal from `--goal X,Y` (adds a red can there)
};

/// Loads a scene by file extension (.sim, .wld, .maz, .txt); an empty path gives the built-in default scene.
WorldModel LoadScene(const std::string& path, const SceneOptions& options = {});

/// Returns a file's text, or nothing when it does not exist (lets parsers run without a disk).
using FileReader = std::function<std::optional<std::string>(const std::string& path)>;

/// Reads files from disk.
FileReader DiskReader();

// Parsers of text buffers; `filename` names the buffer in errors and warnings. They neither touch
// the disk (except through `read`) nor add the default robot or the --goal can (LoadScene does).

/// `.maz`: `|` at even columns (0-based) are vertical walls one cell high, `_` at odd columns are
/// horizontal walls one cell wide; line k is the bottom edge of row k (one cell lower per line);
/// start markers S s U u (up), D d, L l, R r at a cell (at an even column: the cell to its right),
/// upper case also closing the wall below;
/// an optional last line gives the cell size in mm (default 360). Other characters are ignored with
/// a warning. The first start marker in reading order is the start (the others are warned about).
WorldModel ParseMaz(std::string_view text, const std::string& filename);

/// `.wld`: `;`/`#` comments, `width`/`height` (mm), wall lines `x1 y1 x2 y2 [thickness [height
/// [R G B]]]` (mm, 0..255), `push x y phi`/`pop` frames (mm, degrees; nested), `position x y phi`
/// (in the current frame), `floor_texture` (ignored with a warning). Without a position the robot
/// starts at the centre of the declared area facing +x.
WorldModel ParseWld(std::string_view text, const std::string& filename);

/// Micromouse `o---o` text: post lines with `---` walls, cell lines with `|` walls; `S` start cell,
/// `G` goal cells (a red goal can at the centre of all G cells). Without S the robot starts in the
/// bottom-left cell; it faces north when that side is open, else the first open of E, S, W.
WorldModel ParseMicromouse(std::string_view text, const std::string& filename, double cell_size = 0.36);

/// `.sim`: `world FILE` / `maze FILE` (relative to the .sim, `%sim%` = options.sim_root),
/// `object x y phi friction MODEL` (MODEL containing "can": a red goal can, else a pushable box),
/// `can x y phi`, `robi FILE|NAME [program] [x y phi]` (NAME: a built-in robot such as S4Y) and,
/// MBL extensions: `noise FILE.yaml` (the scene's noise figures, over the robot's own) and
/// `post x y R G B` (a fixed coloured post, mm and 0..255). Missing files are InputErrors at the line naming them.
WorldModel ParseSim(std::string_view text, const std::string& filename, const SceneOptions& options,
                    const FileReader& read);

/// Parses any scene text by `filename`'s extension (.sim, .wld, .maz, .txt).
WorldModel ParseScene(std::string_view text, const std::string& filename, const SceneOptions& options,
                      const FileReader& read);

/// A built-in robot by name (case-insensitive, e.g. "S4Y" = robots/s4y.robi), or nothing.
std::optional<RobotSpec> BuiltinRobot(const std::string& name);

/// A robot from a `.robi` path, or a built-in robot's name. InputError when it is neither.
RobotSpec LoadRobot(const std::string& name_or_path);

/// Where a robot file's own noise figures are: NAME.noise.yaml beside NAME.robi.
std::string RobotNoisePath(const std::string& robi_path);
/// That file's figures when `read` finds it (a .robi path; nothing for a built-in robot's name).
std::optional<NoiseModel> LoadRobotNoise(const std::string& name_or_path, const FileReader& read);

}  // namespace mbl

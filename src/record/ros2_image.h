#pragma once
// Camera and edge images in recordings as ROS 2 sensor_msgs/msg/Image or
// sensor_msgs/msg/CompressedImage in CDR (message encoding "cdr", schema encoding "ros2msg"),
// which Foxglove and every ROS 2 tool read: the bytes go in as they are, where JSON's
// foxglove.RawImage needs base64 (a third more bytes to write, hash and compress).
#include <cstddef>
#include <cstdint>
#include <optional>
#include <string>
#include <string_view>

namespace mbl::record {

inline constexpr std::string_view kRos2ImageSchemaName = "sensor_msgs/msg/Image";

/// The ros2msg schema text of sensor_msgs/msg/Image with its dependencies.
std::string_view Ros2ImageSchema();

struct Ros2Image {
  double time = 0;  ///< s (header.stamp)
  std::string frame_id;
  int width = 0, height = 0;  ///< px
  std::string encoding;       ///< "rgb8" or "mono8"
  std::string_view pixels;    ///< rows of `step` bytes (a view into the message)
  uint32_t step = 0;          ///< bytes per row
};

/// Little-endian CDR (XCDR1) of a sensor_msgs/msg/Image: `pixels` is height rows of width *
/// channels bytes.
void Ros2ImageToCdr(double time, std::string_view frame_id, int width, int height, std::string_view encoding,
                    std::string_view pixels, std::string& out);

/// The same message without its pixels: they follow these bytes (no padding comes between).
void Ros2ImageHeadToCdr(double time, std::string_view frame_id, int width, int height, std::string_view encoding,
                        size_t pixel_bytes, std::string& out);

/// The image in a CDR message, or nullopt when the bytes are not one (truncated, lengths that
/// do not fit, big-endian).
std::optional<Ros2Image> Ros2ImageFromCdr(std::string_view cdr);

inline constexpr std::string_view kRos2CompressedImageSchemaName = "sensor_msgs/msg/CompressedImage";

/// The ros2msg schema text of sensor_msgs/msg/CompressedImage with its dependencies.
std::string_view Ros2CompressedImageSchema();

struct Ros2CompressedImage {
  double time = 0;  ///< s (header.stamp)
  std::string frame_id;
  std::string format;     ///< "jpeg" or "png"
  std::string_view data;  ///< the encoded image (a view into the message)
};

/// Little-endian CDR of a sensor_msgs/msg/CompressedImage without its data's bytes: they follow
/// these bytes.
void Ros2CompressedImageHeadToCdr(double time, std::string_view frame_id, std::string_view format, size_t data_bytes,
                                  std::string& out);

/// The compressed image in a CDR message, or nullopt when the bytes are not one.
std::optional<Ros2CompressedImage> Ros2CompressedImageFromCdr(std::string_view cdr);

}  // namespace mbl::record

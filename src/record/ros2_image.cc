#include "record/ros2_image.h"

#include <cmath>
#include <cstring>

namespace mbl::record {

namespace {

// CDR aligns each primitive to its size, counted from the end of the 4-byte encapsulation header.
class CdrOut {
 public:
  explicit CdrOut(std::string& out) : out_(out) {
    out_.clear();
    out_.append("\x00\x01\x00\x00", 4);  // CDR_LE
  }
  void U8(uint8_t v) { out_.push_back(static_cast<char>(v)); }
  void U32(uint32_t v) {
    Align(4);
    char b[4];
    for (int i = 0; i < 4; ++i) b[i] = static_cast<char>((v >> (8 * i)) & 0xff);
    out_.append(b, 4);
  }
  void I32(int32_t v) { U32(static_cast<uint32_t>(v)); }
  void String(std::string_view s) {
    U32(static_cast<uint32_t>(s.size() + 1));
    out_.append(s);
    out_.push_back('\0');
  }
  void Bytes(std::string_view b) {
    U32(static_cast<uint32_t>(b.size()));
    out_.append(b);
  }

 private:
  void Align(size_t n) {
    while ((out_.size() - 4) % n) out_.push_back('\0');
  }
  std::string& out_;
};

class CdrIn {
 public:
  explicit CdrIn(std::string_view in) : in_(in) {}
  bool ok() const { return ok_; }
  uint8_t U8() {
    if (at_ + 1 > in_.size()) return Fail();
    return static_cast<uint8_t>(in_[at_++]);
  }
  uint32_t U32() {
    while ((at_ - 4) % 4) ++at_;
    if (at_ + 4 > in_.size()) return Fail();
    uint32_t v = 0;
    for (size_t i = 0; i < 4; ++i) v |= static_cast<uint32_t>(static_cast<uint8_t>(in_[at_ + i])) << (8 * i);
    at_ += 4;
    return v;
  }
  std::string_view Bytes(uint32_t n) {
    if (n > in_.size() - std::min(at_, in_.size())) {
      Fail();
      return {};
    }
    const std::string_view b = in_.substr(at_, n);
    at_ += n;
    return b;
  }
  std::string String() {
    const uint32_t n = U32();
    const std::string_view b = Bytes(n);
    if (!ok_ || n == 0 || b.back() != '\0') {
      Fail();
      return {};
    }
    return std::string(b.substr(0, n - 1));
  }
  void Skip(size_t n) { at_ += n; }
  size_t Remaining() const { return in_.size() - std::min(at_, in_.size()); }

 private:
  uint8_t Fail() {
    ok_ = false;
    at_ = in_.size();
    return 0;
  }
  std::string_view in_;
  size_t at_ = 0;
  bool ok_ = true;
};

}  // namespace

// The dependencies both image messages name.
#define MBL_ROS2_HEADER_SCHEMA                                                         \
  "================================================================================\n" \
  "MSG: std_msgs/Header\n"                                                             \
  "builtin_interfaces/Time stamp\n"                                                    \
  "string frame_id\n"                                                                  \
  "================================================================================\n" \
  "MSG: builtin_interfaces/Time\n"                                                     \
  "int32 sec\n"                                                                        \
  "uint32 nanosec\n"

std::string_view Ros2ImageSchema() {
  return "std_msgs/Header header\n"
         "uint32 height\n"
         "uint32 width\n"
         "string encoding\n"
         "uint8 is_bigendian\n"
         "uint32 step\n"
         "uint8[] data\n" MBL_ROS2_HEADER_SCHEMA;
}

std::string_view Ros2CompressedImageSchema() {
  return "std_msgs/Header header\n"
         "string format\n"
         "uint8[] data\n" MBL_ROS2_HEADER_SCHEMA;
}
#undef MBL_ROS2_HEADER_SCHEMA

namespace {
void HeaderToCdr(double time, std::string_view frame_id, CdrOut& o) {
  auto sec = static_cast<int64_t>(std::floor(time));
  int64_t nanosec = std::llround((time - static_cast<double>(sec)) * 1e9);
  if (nanosec >= 1000000000) {
    ++sec;
    nanosec -= 1000000000;
  }
  o.I32(static_cast<int32_t>(sec));
  o.U32(static_cast<uint32_t>(nanosec));
  o.String(frame_id);
}

// The header, or false when the bytes are not little-endian CDR.
bool HeaderFromCdr(std::string_view cdr, CdrIn& in, double& time, std::string& frame_id) {
  if (cdr.size() < 4 || cdr[0] != 0 || cdr[1] != 1) return false;  // CDR_LE only
  in.Skip(4);
  const auto sec = static_cast<int32_t>(in.U32());
  const uint32_t nanosec = in.U32();
  time = sec + nanosec * 1e-9;
  frame_id = in.String();
  return in.ok();
}
}  // namespace

void Ros2ImageHeadToCdr(double time, std::string_view frame_id, int width, int height, std::string_view encoding,
                        size_t pixel_bytes, std::string& out) {
  CdrOut o(out);
  HeaderToCdr(time, frame_id, o);
  o.U32(static_cast<uint32_t>(height));
  o.U32(static_cast<uint32_t>(width));
  o.String(encoding);
  o.U8(0);
  o.U32(height > 0 ? static_cast<uint32_t>(pixel_bytes / static_cast<size_t>(height)) : 0);
  o.U32(static_cast<uint32_t>(pixel_bytes));  // the data sequence's length; its bytes follow
}

void Ros2ImageToCdr(double time, std::string_view frame_id, int width, int height, std::string_view encoding,
                    std::string_view pixels, std::string& out) {
  Ros2ImageHeadToCdr(time, frame_id, width, height, encoding, pixels.size(), out);
  out.append(pixels);
}

std::optional<Ros2Image> Ros2ImageFromCdr(std::string_view cdr) {
  CdrIn in(cdr);
  Ros2Image image;
  if (!HeaderFromCdr(cdr, in, image.time, image.frame_id)) return std::nullopt;
  image.height = static_cast<int>(in.U32());
  image.width = static_cast<int>(in.U32());
  image.encoding = in.String();
  if (in.U8() != 0) return std::nullopt;
  image.step = in.U32();
  const uint32_t n = in.U32();
  image.pixels = in.Bytes(n);
  if (!in.ok() || image.height < 0 || image.width < 0 ||
      static_cast<uint64_t>(image.step) * static_cast<uint64_t>(image.height) != n) {
    return std::nullopt;
  }
  return image;
}

void Ros2CompressedImageHeadToCdr(double time, std::string_view frame_id, std::string_view format, size_t data_bytes,
                                  std::string& out) {
  CdrOut o(out);
  HeaderToCdr(time, frame_id, o);
  o.String(format);
  o.U32(static_cast<uint32_t>(data_bytes));  // the data sequence's length; its bytes follow
}

std::optional<Ros2CompressedImage> Ros2CompressedImageFromCdr(std::string_view cdr) {
  CdrIn in(cdr);
  Ros2CompressedImage image;
  if (!HeaderFromCdr(cdr, in, image.time, image.frame_id)) return std::nullopt;
  image.format = in.String();
  image.data = in.Bytes(in.U32());
  if (!in.ok() || in.Remaining() != 0) return std::nullopt;
  return image;
}

}  // namespace mbl::record

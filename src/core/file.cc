#include "core/file.h"

#include <filesystem>
#include <fstream>

#include "core/error.h"

namespace mbl {

void WriteFileAtomically(const std::string& path, std::string_view text, const std::string& what) {
  const std::string tmp = path + ".tmp";
  {
    std::ofstream out(tmp, std::ios::binary | std::ios::trunc);
    if (!out) throw InputError({path, 0, 0}, "cannot write " + what);
    out.write(text.data(), static_cast<std::streamsize>(text.size()));
    out.flush();
    if (!out) throw InputError({path, 0, 0}, "cannot write " + what);
  }
  std::error_code ec;
  std::filesystem::rename(tmp, path, ec);
  if (ec) throw InputError({path, 0, 0}, "cannot replace " + what + ": " + ec.message());
}

}  // namespace mbl

#include "core/file.h"

#include <filesystem>
#include <fstream>

namespace mbl {

namespace {

// The offset of the first byte that is not part of valid UTF-8, or npos.
size_t InvalidUtf8At(std::string_view text) {
  size_t i = 0;
  while (i < text.size()) {
    const auto c = static_cast<unsigned char>(text[i]);
    if (c < 0x80) {
      ++i;
      continue;
    }
    // Lead bytes of 2-, 3- and 4-byte sequences; the second byte's range excludes overlong
    // forms, surrogates and code points past U+10FFFF (RFC 3629).
    size_t length = 0;
    unsigned char lo = 0x80, hi = 0xbf;
    if (c >= 0xc2 && c <= 0xdf) {
      length = 2;
    } else if (c >= 0xe0 && c <= 0xef) {
      length = 3;
      if (c == 0xe0) lo = 0xa0;
      if (c == 0xed) hi = 0x9f;
    } else if (c >= 0xf0 && c <= 0xf4) {
      length = 4;
      if (c == 0xf0) lo = 0x90;
      if (c == 0xf4) hi = 0x8f;
    } else {
      return i;
    }
    if (i + length > text.size()) return i;
    for (size_t k = 1; k < length; ++k) {
      const auto b = static_cast<unsigned char>(text[i + k]);
      if (b < (k == 1 ? lo : 0x80) || b > (k == 1 ? hi : 0xbf)) return i;
    }
    i += length;
  }
  return std::string_view::npos;
}

}  // namespace

std::optional<SourceLocation> FindInvalidUtf8(std::string_view text) {
  const size_t at = InvalidUtf8At(text);
  if (at == std::string_view::npos) return std::nullopt;
  // Columns count characters (the bytes before `at` are valid UTF-8).
  int line = 1, column = 1;
  for (size_t i = 0; i < at; ++i) {
    const auto c = static_cast<unsigned char>(text[i]);
    if (c == '\n') {
      ++line;
      column = 1;
    } else if ((c & 0xc0) != 0x80) {
      ++column;
    }
  }
  return SourceLocation{"", line, column};
}

std::string EscapeInvalidUtf8(std::string_view text) {
  static const char* hex = "0123456789abcdef";
  std::string out;
  for (size_t at = InvalidUtf8At(text); at != std::string_view::npos; at = InvalidUtf8At(text)) {
    out += text.substr(0, at);
    const auto b = static_cast<unsigned char>(text[at]);
    out += std::string("\\x") + hex[b >> 4] + hex[b & 15];
    text.remove_prefix(at + 1);
  }
  out += text;
  return out;
}

std::string ReadInputBytes(const std::string& path, const std::string& what, const SourceLocation& where) {
  SourceLocation at = where;
  if (at.file.empty()) at = {path, 0, 0};
  // Named after `where` (e.g. the scene line that includes it), a message names the file too.
  const std::string named = where.file.empty() ? what : what + " '" + path + "'";
  if (FindInvalidUtf8(path)) throw InputError(at, "the name of the " + what + " is not valid UTF-8");
  std::error_code ec;
  const auto status = std::filesystem::status(path, ec);
  if (ec || !std::filesystem::exists(status)) throw InputError(at, "cannot open " + named);
  if (std::filesystem::is_directory(status)) throw InputError(at, "cannot read " + named + ": it is a directory");
  if (!std::filesystem::is_regular_file(status)) throw InputError(at, "cannot read " + named + ": not a regular file");
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError(at, "cannot open " + named);
  std::string text;
  // Read in blocks up to the limit: the size the file system reports is not trusted (it may
  // change under us).
  char block[1 << 16];
  while (in) {
    in.read(block, sizeof block);
    text.append(block, static_cast<size_t>(in.gcount()));
    if (text.size() > kMaxInputFileBytes) {
      throw InputError(
          at, named + " is larger than the " + std::to_string(kMaxInputFileBytes >> 20) + " MiB limit for input files");
    }
  }
  if (in.bad()) throw InputError(at, "cannot read " + named);
  return text;
}

std::string ReadInputFile(const std::string& path, const std::string& what, const SourceLocation& where) {
  std::string text = ReadInputBytes(path, what, where);
  if (const auto bad = FindInvalidUtf8(text)) {
    throw InputError({path, bad->line, bad->column},
                     "invalid UTF-8 in " + what + " (the files MBL reads are UTF-8 text)");
  }
  return text;
}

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

#include <fcntl.h>
#include <sys/mman.h>
#include <sys/stat.h>
#include <unistd.h>
#include <zstd.h>

#include <algorithm>
#include <cerrno>
#include <cstring>

#include "record/mcap.h"
#include "record/mcap_bytes.h"

namespace mbl::mcap {

using detail::In;

namespace {

constexpr uint64_t kRecordPrefix = 1 + 8;  // opcode, content length
constexpr uint64_t kFooterRecord = kRecordPrefix + 8 + 8 + 4;

std::string_view MagicView() { return {reinterpret_cast<const char*>(kMagic), 8}; }

}  // namespace

struct McapReader::Mapping {
  void* data = nullptr;
  size_t size = 0;
  ~Mapping() {
    if (data) ::munmap(data, size);
  }
};

McapReader::McapReader(McapReader&&) noexcept = default;
McapReader& McapReader::operator=(McapReader&&) noexcept = default;
McapReader::~McapReader() = default;

McapReader McapReader::Open(const std::string& path, ReaderOptions options) {
  McapReader r;
  r.name_ = path;
  r.options_ = options;
  const int fd = ::open(path.c_str(), O_RDONLY | O_CLOEXEC);
  if (fd < 0) throw McapError(path + ": cannot open: " + std::strerror(errno));
  struct stat st {};
  if (::fstat(fd, &st) != 0) {
    ::close(fd);
    throw McapError(path + ": cannot stat: " + std::strerror(errno));
  }
  auto mapping = std::make_shared<Mapping>();
  mapping->size = static_cast<size_t>(st.st_size);
  if (mapping->size > 0) {
    void* p = ::mmap(nullptr, mapping->size, PROT_READ, MAP_PRIVATE, fd, 0);
    if (p == MAP_FAILED) {
      ::close(fd);
      throw McapError(path + ": cannot map: " + std::strerror(errno));
    }
    mapping->data = p;
  }
  ::close(fd);
  r.file_ = std::string_view(static_cast<const char*>(mapping->data), mapping->size);
  r.mapping_ = std::move(mapping);
  r.Init();
  return r;
}

McapReader McapReader::FromBytes(std::span<const uint8_t> bytes, ReaderOptions options, std::string name) {
  McapReader r;
  r.name_ = std::move(name);
  r.options_ = options;
  r.file_ = std::string_view(reinterpret_cast<const char*>(bytes.data()), bytes.size());
  r.Init();
  return r;
}

McapError McapReader::Error(uint64_t at, const std::string& what) const {
  return McapError(name_ + ": byte " + std::to_string(at) + ": " + what);
}

McapReader::Record McapReader::RecordAt(uint64_t at, uint64_t end) const {
  if (end > file_.size()) end = file_.size();
  if (at > end || end - at < kRecordPrefix) throw Error(at, "record header runs past the end of the file");
  Record r;
  r.op = static_cast<uint8_t>(file_[at]);
  uint64_t length = 0;
  std::memcpy(&length, file_.data() + at + 1, 8);
  if (length > end - at - kRecordPrefix) {
    throw Error(at, "record of " + std::to_string(length) + " bytes runs past the end of its section");
  }
  r.at = at;
  r.body = file_.substr(at + kRecordPrefix, length);
  r.next = at + kRecordPrefix + length;
  return r;
}

void McapReader::Init() {
  if (file_.size() < 8 || file_.substr(0, 8) != MagicView()) {
    throw Error(0, "not an MCAP file (expected the magic bytes 89 4D 43 41 50 30 0D 0A)");
  }
  const Record header = RecordAt(8, file_.size());
  if (header.op != kHeader) throw Error(8, "expected the Header record (opcode 0x01)");
  try {
    In in(header.body, 8 + kRecordPrefix, "Header");
    profile_ = in.Str();
    library_ = in.Str();
  } catch (const McapError& e) {
    throw McapError(name_ + ": " + e.what());
  }
  data_start_ = header.next;

  // A complete file ends in Footer + magic; anything else was cut off and is scanned.
  const uint64_t n = file_.size();
  if (n >= data_start_ + kFooterRecord + 8 && file_.substr(n - 8) == MagicView() &&
      static_cast<uint8_t>(file_[n - 8 - kFooterRecord]) == kFooter) {
    const uint64_t footer_at = n - 8 - kFooterRecord;
    const Record footer = RecordAt(footer_at, n - 8);
    if (footer.body.size() != 20) throw Error(footer_at, "Footer record must be 20 bytes");
    In in(footer.body, footer_at + kRecordPrefix, "Footer");
    const uint64_t summary_start = in.U64();
    const uint64_t summary_offset_start = in.U64();
    const uint32_t summary_crc = in.U32();
    if (summary_start != 0) {
      ReadSummary(summary_start, summary_offset_start, summary_crc, footer_at);
      if (!chunks_.empty() || stats_.message_count == 0) return;
      // A summary without chunk indexes (an allowed writer option): find the chunks by a scan,
      // which finds the attachments and metadata again.
      attachments_.clear();
      metadata_.clear();
      Scan(summary_start);
      return;
    }
    Scan(footer_at);  // a valid file without a summary
    return;
  }
  truncated_ = true;
  Scan(n);
}

void McapReader::ReadSummary(uint64_t summary_start, uint64_t summary_offset_start, uint32_t summary_crc,
                             uint64_t footer_at) {
  if (summary_start < data_start_ || summary_start > footer_at) {
    throw Error(footer_at, "Footer summary_start " + std::to_string(summary_start) + " is outside the file");
  }
  if (summary_offset_start != 0 && (summary_offset_start < summary_start || summary_offset_start > footer_at)) {
    throw Error(footer_at,
                "Footer summary_offset_start " + std::to_string(summary_offset_start) + " is outside the summary");
  }
  if (options_.validate_crcs && summary_crc != 0) {
    const uint32_t crc = Crc32(file_.substr(summary_start, footer_at + kRecordPrefix + 16 - summary_start));
    if (crc != summary_crc) throw Error(summary_start, "summary CRC mismatch");
  }
  const uint64_t end = summary_offset_start != 0 ? summary_offset_start : footer_at;
  bool have_stats = false;
  for (uint64_t at = summary_start; at < end;) {
    const Record r = RecordAt(at, end);
    if (r.op == kStatistics) have_stats = true;
    ParseRecord(r, true);
    at = r.next;
  }
  // The Data End record sits right before the summary (when the writer wrote one).
  if (summary_start >= data_start_ + kRecordPrefix + 4) {
    const uint64_t at = summary_start - kRecordPrefix - 4;
    if (static_cast<uint8_t>(file_[at]) == kDataEnd) {
      const Record r = RecordAt(at, summary_start);
      if (r.body.size() >= 4) {
        data_end_at_ = at;
        std::memcpy(&data_crc_, r.body.data(), 4);
      }
    }
  }
  std::sort(chunks_.begin(), chunks_.end(),
            [](const ChunkIndex& a, const ChunkIndex& b) { return a.chunk_start_offset < b.chunk_start_offset; });
  for (const ChunkIndex& c : chunks_) {
    if (c.chunk_start_offset < data_start_ || c.chunk_start_offset > summary_start ||
        c.chunk_length > summary_start - c.chunk_start_offset) {
      throw Error(c.chunk_start_offset, "Chunk Index points outside the data section");
    }
  }
  if (!have_stats) {
    stats_.chunk_count = static_cast<uint32_t>(chunks_.size());
    stats_.channel_count = static_cast<uint32_t>(channels_.size());
    stats_.schema_count = static_cast<uint16_t>(schemas_.size());
  }
}

void McapReader::Scan(uint64_t end) {
  // Every complete record is read; the first one that runs past the end stops the scan.
  uint64_t at = data_start_;
  uint8_t last_op = 0;
  while (at < end) {
    if (end - at < kRecordPrefix) {
      truncation_note_ = "incomplete record header at byte " + std::to_string(at);
      break;
    }
    uint64_t length = 0;
    std::memcpy(&length, file_.data() + at + 1, 8);
    if (length > end - at - kRecordPrefix) {
      truncation_note_ = "incomplete record (opcode " + std::to_string(static_cast<uint8_t>(file_[at])) + ", " +
                         std::to_string(length) + " bytes) at byte " + std::to_string(at);
      break;
    }
    last_op = static_cast<uint8_t>(file_[at]);
    const Record r = RecordAt(at, end);
    if (r.op == kDataEnd) {
      data_end_at_ = at;
      if (r.body.size() >= 4) std::memcpy(&data_crc_, r.body.data(), 4);
      break;
    }
    if (r.op == kFooter) break;
    if (r.op == kMessageIndex && !chunks_.empty()) {
      In in(r.body, at + kRecordPrefix, "Message Index");
      const uint16_t channel = in.U16();
      ChunkIndex& c = chunks_.back();
      c.message_index_offsets[channel] = at;
      c.message_index_length = r.next - (c.chunk_start_offset + c.chunk_length);
    } else {
      ParseRecord(r, false);
    }
    at = r.next;
  }
  // Cut off after the last chunk: some of its message indexes may be missing, so walk it instead.
  if (!truncation_note_.empty() && !chunks_.empty() && (last_op == kChunk || last_op == kMessageIndex)) {
    chunks_.back().message_index_offsets.clear();
    chunks_.back().message_index_length = 0;
  }
  // Count what the scan found (a summary would have told).
  stats_ = {};
  stats_.schema_count = static_cast<uint16_t>(schemas_.size());
  stats_.channel_count = static_cast<uint32_t>(channels_.size());
  stats_.attachment_count = static_cast<uint32_t>(attachments_.size());
  stats_.metadata_count = static_cast<uint32_t>(metadata_.size());
  stats_.chunk_count = static_cast<uint32_t>(chunks_.size());
  bool first = true;
  auto count = [&](const Message& m) {
    ++stats_.message_count;
    ++stats_.channel_message_counts[m.channel_id];
    if (first || m.log_time < stats_.message_start_time) stats_.message_start_time = m.log_time;
    stats_.message_end_time = std::max(stats_.message_end_time, m.log_time);
    first = false;
    return true;
  };
  for (const Message& m : loose_) count(m);
  for (size_t i = 0; i < chunks_.size(); ++i) {
    // Schemas and channels may also sit inside chunks (other writers put them there).
    const std::string_view records = ChunkRecords(i);
    const uint64_t base = chunks_[i].chunk_start_offset;
    for (uint64_t p = 0; p < records.size();) {
      const Record r = ChunkRecordAt(records, p, base);
      if (r.op == kSchema || r.op == kChannel) ParseRecord(r, false);
      if (r.op == kMessage) count(ParseMessage(r, base));
      p = r.next;
    }
  }
  stats_.schema_count = static_cast<uint16_t>(schemas_.size());
  stats_.channel_count = static_cast<uint32_t>(channels_.size());
}

McapReader::Record McapReader::ChunkRecordAt(std::string_view records, uint64_t p, uint64_t chunk_at) const {
  if (p > records.size() || records.size() - p < kRecordPrefix) {
    throw Error(chunk_at, "record header at byte " + std::to_string(p) + " of the chunk's records runs past its end");
  }
  Record r;
  r.op = static_cast<uint8_t>(records[p]);
  uint64_t length = 0;
  std::memcpy(&length, records.data() + p + 1, 8);
  if (length > records.size() - p - kRecordPrefix) {
    throw Error(chunk_at, "record at byte " + std::to_string(p) + " of the chunk's records runs past its end");
  }
  r.at = p;
  r.body = records.substr(p + kRecordPrefix, length);
  r.next = p + kRecordPrefix + length;
  return r;
}

Message McapReader::ParseMessage(const Record& r, uint64_t base) const {
  if (r.op != kMessage)
    throw Error(base, "expected a Message record at byte " + std::to_string(r.at) + " of the chunk");
  In in(r.body, base, "Message");
  Message m;
  try {
    m.channel_id = in.U16();
    m.sequence = in.U32();
    m.log_time = in.U64();
    m.publish_time = in.U64();
    m.data = in.Rest();
  } catch (const McapError& e) {
    throw McapError(name_ + ": " + e.what());
  }
  return m;
}

void McapReader::ParseRecord(const Record& r, bool in_summary) {
  const uint64_t body_at = r.at + kRecordPrefix;
  try {
    switch (r.op) {
      case kSchema: {
        In in(r.body, body_at, "Schema");
        Schema s;
        s.id = in.U16();
        s.name = in.Str();
        s.encoding = in.Str();
        s.data = std::string(in.Bytes32());
        if (s.id == 0) throw Error(r.at, "Schema id 0 is reserved");
        schemas_[s.id] = std::move(s);
        break;
      }
      case kChannel: {
        In in(r.body, body_at, "Channel");
        Channel c;
        c.id = in.U16();
        c.schema_id = in.U16();
        c.topic = in.Str();
        c.message_encoding = in.Str();
        c.metadata = in.StrMap();
        channels_[c.id] = std::move(c);
        break;
      }
      case kChunk: {
        if (in_summary) throw Error(r.at, "Chunk record in the summary section");
        In in(r.body, body_at, "Chunk");
        ChunkIndex c;
        c.message_start_time = in.U64();
        c.message_end_time = in.U64();
        c.uncompressed_size = in.U64();
        in.U32();  // CRC, checked when the chunk is read
        c.compression = in.Str();
        c.compressed_size = in.U64();
        in.Take(c.compressed_size);
        c.chunk_start_offset = r.at;
        c.chunk_length = r.next - r.at;
        chunks_.push_back(std::move(c));
        break;
      }
      case kChunkIndex: {
        In in(r.body, body_at, "Chunk Index");
        ChunkIndex c;
        c.message_start_time = in.U64();
        c.message_end_time = in.U64();
        c.chunk_start_offset = in.U64();
        c.chunk_length = in.U64();
        c.message_index_offsets = in.U16U64Map();
        c.message_index_length = in.U64();
        c.compression = in.Str();
        c.compressed_size = in.U64();
        c.uncompressed_size = in.U64();
        chunks_.push_back(std::move(c));
        break;
      }
      case kMessage:
        if (in_summary) throw Error(r.at, "Message record in the summary section");
        loose_.push_back(ParseMessage(r, body_at));
        loose_at_.push_back(r.at);
        break;
      case kAttachment:
        if (in_summary) throw Error(r.at, "Attachment record in the summary section");
        attachments_.push_back({r.at, r.next - r.at});
        break;
      case kAttachmentIndex: {
        In in(r.body, body_at, "Attachment Index");
        const uint64_t offset = in.U64();
        const uint64_t length = in.U64();
        attachments_.push_back({offset, length});
        break;
      }
      case kMetadata:
        if (in_summary) throw Error(r.at, "Metadata record in the summary section");
        metadata_.push_back({r.at, r.next - r.at});
        break;
      case kMetadataIndex: {
        In in(r.body, body_at, "Metadata Index");
        const uint64_t offset = in.U64();
        const uint64_t length = in.U64();
        metadata_.push_back({offset, length});
        break;
      }
      case kStatistics: {
        In in(r.body, body_at, "Statistics");
        stats_.message_count = in.U64();
        stats_.schema_count = in.U16();
        stats_.channel_count = in.U32();
        stats_.attachment_count = in.U32();
        stats_.metadata_count = in.U32();
        stats_.chunk_count = in.U32();
        stats_.message_start_time = in.U64();
        stats_.message_end_time = in.U64();
        stats_.channel_message_counts = in.U16U64Map();
        break;
      }
      case kHeader: throw Error(r.at, "a second Header record");
      default: break;  // Message Index, Summary Offset, Data End, and unknown (future) opcodes
    }
  } catch (const McapError& e) {
    const std::string what = e.what();
    if (what.rfind(name_ + ":", 0) == 0) throw;
    throw McapError(name_ + ": " + what);
  }
}

const Channel* McapReader::FindChannel(std::string_view topic) const {
  for (const auto& [id, c] : channels_) {
    if (c.topic == topic) return &c;
  }
  return nullptr;
}

std::string_view McapReader::ChunkRecords(size_t chunk) const {
  if (chunk >= chunks_.size()) throw McapError(name_ + ": no chunk " + std::to_string(chunk));
  if (chunk == cached_chunk_) return cache_;
  const ChunkIndex& c = chunks_[chunk];
  const Record r = RecordAt(c.chunk_start_offset, file_.size());
  if (r.op != kChunk) throw Error(r.at, "expected a Chunk record (opcode 0x06)");
  In in(r.body, r.at + kRecordPrefix, "Chunk");
  uint64_t uncompressed_size = 0;
  uint32_t crc = 0;
  std::string compression;
  std::string_view payload;
  try {
    in.U64();
    in.U64();
    uncompressed_size = in.U64();
    crc = in.U32();
    compression = in.Str();
    payload = in.Bytes64();
  } catch (const McapError& e) {
    throw McapError(name_ + ": " + e.what());
  }
  if (uncompressed_size > options_.max_chunk_size) {
    throw Error(r.at, "chunk declares " + std::to_string(uncompressed_size) + " uncompressed bytes (limit " +
                          std::to_string(options_.max_chunk_size) + ")");
  }
  cached_chunk_ = SIZE_MAX;
  if (compression.empty()) {
    if (payload.size() != uncompressed_size) throw Error(r.at, "uncompressed chunk size does not match its records");
    cache_.assign(payload);
  } else if (compression == "zstd") {
    cache_.resize(uncompressed_size);
    const size_t n = ZSTD_decompress(cache_.data(), cache_.size(), payload.data(), payload.size());
    if (ZSTD_isError(n)) throw Error(r.at, std::string("zstd: ") + ZSTD_getErrorName(n));
    if (n != uncompressed_size)
      throw Error(
          r.at, "chunk decompressed to " + std::to_string(n) + " bytes, declared " + std::to_string(uncompressed_size));
  } else {
    throw Error(r.at, "unsupported chunk compression '" + compression + "' (zstd or none)");
  }
  if (options_.validate_crcs && crc != 0 && Crc32(cache_) != crc) throw Error(r.at, "chunk CRC mismatch");
  cached_chunk_ = chunk;
  return cache_;
}

std::vector<IndexEntry> McapReader::MessageIndex(size_t chunk, uint16_t channel) const {
  if (chunk >= chunks_.size()) throw McapError(name_ + ": no chunk " + std::to_string(chunk));
  const ChunkIndex& c = chunks_[chunk];
  std::vector<IndexEntry> out;
  const auto it = c.message_index_offsets.find(channel);
  if (it != c.message_index_offsets.end()) {
    const Record r = RecordAt(it->second, file_.size());
    if (r.op != kMessageIndex) throw Error(r.at, "expected a Message Index record (opcode 0x07)");
    In in(r.body, r.at + kRecordPrefix, "Message Index");
    try {
      if (in.U16() != channel) throw Error(r.at, "Message Index of another channel");
      In entries(in.Bytes32(), r.at + kRecordPrefix + 6, "Message Index");
      while (!entries.Done()) {
        IndexEntry e;
        e.log_time = entries.U64();
        e.offset = entries.U64();
        out.push_back(e);
      }
    } catch (const McapError& e) {
      const std::string what = e.what();
      if (what.rfind(name_ + ":", 0) == 0) throw;
      throw McapError(name_ + ": " + what);
    }
  } else if (c.message_index_offsets.empty()) {
    // No indexes (e.g. the process died between a chunk and its indexes): walk the chunk.
    const std::string_view records = ChunkRecords(chunk);
    for (uint64_t p = 0; p < records.size();) {
      const Record r = ChunkRecordAt(records, p, c.chunk_start_offset);
      if (r.op == kMessage && r.body.size() >= 22) {
        uint16_t ch = 0;
        uint64_t t = 0;
        std::memcpy(&ch, r.body.data(), 2);
        std::memcpy(&t, r.body.data() + 6, 8);
        if (ch == channel) out.push_back({t, p});
      }
      p = r.next;
    }
  }
  std::stable_sort(out.begin(), out.end(),
                   [](const IndexEntry& a, const IndexEntry& b) { return a.log_time < b.log_time; });
  return out;
}

uint64_t McapReader::MessageCountIn(size_t chunk, uint16_t channel) const {
  if (chunk >= chunks_.size()) throw McapError(name_ + ": no chunk " + std::to_string(chunk));
  const ChunkIndex& c = chunks_[chunk];
  const auto it = c.message_index_offsets.find(channel);
  if (it != c.message_index_offsets.end()) {
    const Record r = RecordAt(it->second, file_.size());
    if (r.op != kMessageIndex || r.body.size() < 6) throw Error(r.at, "expected a Message Index record (opcode 0x07)");
    uint32_t bytes = 0;
    std::memcpy(&bytes, r.body.data() + 2, 4);
    return bytes / 16;
  }
  if (!c.message_index_offsets.empty()) return 0;
  return MessageIndex(chunk, channel).size();
}

Message McapReader::MessageAt(size_t chunk, uint64_t offset) const {
  const std::string_view records = ChunkRecords(chunk);
  const uint64_t base = chunks_[chunk].chunk_start_offset;
  return ParseMessage(ChunkRecordAt(records, offset, base), base);
}

void McapReader::ChunkMessages(size_t chunk, const std::function<bool(const Message&)>& visit,
                               std::optional<uint16_t> channel) const {
  const std::string_view records = ChunkRecords(chunk);
  const uint64_t base = chunks_[chunk].chunk_start_offset;
  for (uint64_t p = 0; p < records.size();) {
    const Record r = ChunkRecordAt(records, p, base);
    p = r.next;
    if (r.op != kMessage) continue;
    const Message m = ParseMessage(r, base);
    if (channel && m.channel_id != *channel) continue;
    if (!visit(m)) return;
  }
}

void McapReader::AllMessages(const std::function<bool(const Message&)>& visit, std::optional<uint16_t> channel) const {
  bool go = true;
  for (const Message& m : loose_) {
    if (channel && m.channel_id != *channel) continue;
    if (!visit(m)) return;
  }
  for (size_t i = 0; i < chunks_.size() && go; ++i) {
    ChunkMessages(
        i, [&](const Message& m) { return go = visit(m); }, channel);
  }
}

Attachment McapReader::ParseAttachment(const Span& s) const {
  const Record r = RecordAt(s.offset, file_.size());
  if (r.op != kAttachment) throw Error(s.offset, "expected an Attachment record (opcode 0x09)");
  In in(r.body, r.at + kRecordPrefix, "Attachment");
  Attachment a;
  try {
    a.log_time = in.U64();
    a.create_time = in.U64();
    a.name = in.Str();
    a.media_type = in.Str();
    a.data = std::string(in.Bytes64());
    const size_t fields = in.Pos();
    const uint32_t crc = in.U32();
    if (options_.validate_crcs && crc != 0 && Crc32(r.body.substr(0, fields)) != crc) {
      throw Error(s.offset, "attachment '" + a.name + "' CRC mismatch");
    }
  } catch (const McapError& e) {
    const std::string what = e.what();
    if (what.rfind(name_ + ":", 0) == 0) throw;
    throw McapError(name_ + ": " + what);
  }
  return a;
}

std::vector<Attachment> McapReader::Attachments() const {
  std::vector<Attachment> out;
  for (const Span& s : attachments_) out.push_back(ParseAttachment(s));
  return out;
}

std::optional<Attachment> McapReader::FindAttachment(std::string_view name) const {
  for (const Span& s : attachments_) {
    Attachment a = ParseAttachment(s);
    if (a.name == name) return a;
  }
  return std::nullopt;
}

std::vector<Metadata> McapReader::AllMetadata() const {
  std::vector<Metadata> out;
  for (const Span& s : metadata_) {
    const Record r = RecordAt(s.offset, file_.size());
    if (r.op != kMetadata) throw Error(s.offset, "expected a Metadata record (opcode 0x0C)");
    In in(r.body, r.at + kRecordPrefix, "Metadata");
    Metadata m;
    try {
      m.name = in.Str();
      m.metadata = in.StrMap();
    } catch (const McapError& e) {
      throw McapError(name_ + ": " + e.what());
    }
    out.push_back(std::move(m));
  }
  return out;
}

std::optional<Metadata> McapReader::FindMetadata(std::string_view name) const {
  for (Metadata& m : AllMetadata()) {
    if (m.name == name) return std::move(m);
  }
  return std::nullopt;
}

std::vector<std::string> McapReader::VerifyCrcs() const {
  std::vector<std::string> problems;
  if (data_end_at_ && data_crc_ != 0 && Crc32(file_.substr(0, *data_end_at_)) != data_crc_) {
    problems.push_back(name_ + ": data section CRC mismatch");
  }
  ReaderOptions strict = options_;
  strict.validate_crcs = true;
  McapReader copy;
  copy.name_ = name_;
  copy.file_ = file_;
  copy.options_ = strict;
  copy.chunks_ = chunks_;
  copy.attachments_ = attachments_;
  for (size_t i = 0; i < chunks_.size(); ++i) {
    try {
      copy.ChunkRecords(i);
    } catch (const McapError& e) {
      problems.push_back(e.what());
    }
  }
  for (const Span& s : attachments_) {
    try {
      copy.ParseAttachment(s);
    } catch (const McapError& e) {
      problems.push_back(e.what());
    }
  }
  return problems;
}

}  // namespace mbl::mcap

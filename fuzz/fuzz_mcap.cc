// libFuzzer target for the MCAP reader: any input opens and reads completely (every chunk,
// index, message, attachment and metadata record) or throws McapError; nothing else.
#include <cstdint>
#include <span>

#include "record/mcap.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  try {
    mbl::mcap::ReaderOptions options;
    options.max_chunk_size = 1 << 24;       // keep declared sizes from exhausting memory
    options.validate_crcs = size % 2 == 0;  // half the inputs get past the CRCs into the parsers
    const auto r = mbl::mcap::McapReader::FromBytes(std::span<const uint8_t>(data, size), options, "fuzz.mcap");
    uint64_t n = 0;
    r.AllMessages([&](const mbl::mcap::Message& m) { return n += m.data.size(), true; });
    for (size_t c = 0; c < r.Chunks().size(); ++c) {
      for (const auto& [id, channel] : r.Channels()) {
        for (const auto& e : r.MessageIndex(c, id)) n += r.MessageAt(c, e.offset).log_time & 1;
        n += r.MessageCountIn(c, id);
      }
    }
    for (const auto& a : r.Attachments()) n += a.data.size();
    for (const auto& m : r.AllMetadata()) n += m.metadata.size();
    (void)r.VerifyCrcs();
    (void)n;
  } catch (const mbl::mcap::McapError&) {}
  return 0;
}

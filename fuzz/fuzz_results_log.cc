// libFuzzer target for results logs (`mbl eval --resume FILE`, `mbl eval compare A B`;
// src/batch/results_log.h) and the run records in them (app/eval.h). Any input is a log whose
// jobs are below its header's count, or an InputError; every record's result is a run or an
// InputError; nothing else.
#include <cstdint>
#include <cstdlib>
#include <string>

#include "app/eval.h"
#include "batch/results_log.h"
#include "core/error.h"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    const mbl::batch::LogContents log = mbl::batch::ParseResultsLog(text, "fuzz/results.jsonl");
    const size_t jobs = log.header["jobs"].get<size_t>();
    for (const auto& [job, done] : log.done) {
      if (job >= jobs || log.lost.contains(job)) std::abort();
      try {
        const mbl::app::RunResult r = mbl::app::RunFromRecord(done.result, {"fuzz/results.jsonl", 0, 0});
        if (mbl::app::RunRecord(r)["seed"] != done.result["seed"]) std::abort();
      } catch (const mbl::InputError&) {}
    }
  } catch (const mbl::InputError&) {}
  return 0;
}

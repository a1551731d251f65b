#include "batch/results_log.h"

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <sstream>

#include "core/error.h"
#include "core/file.h"

namespace mbl::batch {
namespace {

constexpr int kFormat = 1;

// What differs between two headers, as "config.seeds: 10 here, 5 in the log".
std::string FirstDifference(const nlohmann::json& want, const nlohmann::json& have, const std::string& at = "") {
  if (want.is_object() && have.is_object()) {
    for (const auto& [key, value] : want.items()) {
      const std::string name = at.empty() ? key : at + "." + key;
      if (!have.contains(key)) return name + " is missing from the log";
      if (std::string d = FirstDifference(value, have[key], name); !d.empty()) return d;
    }
    for (const auto& [key, value] : have.items())
      if (!want.contains(key)) return (at.empty() ? key : at + "." + key) + " is in the log only";
    return "";
  }
  if (want == have) return "";
  return at + ": " + want.dump() + " here, " + have.dump() + " in the log";
}

}  // namespace

LogContents ReadResultsLog(const std::string& path) {
  return ParseResultsLog(ReadInputFile(path, "results log"), path);
}

LogContents ParseResultsLog(const std::string& text, const std::string& path) {
  LogContents log;
  size_t jobs = 0;
  int line_no = 0;
  for (size_t at = 0; at < text.size();) {
    const size_t end = text.find('\n', at);
    ++line_no;
    if (end == std::string::npos) break;  // torn: the batch was killed while writing it
    const std::string_view line(text.data() + at, end - at);
    at = end + 1;
    const SourceLocation where{path, line_no, 0};
    nlohmann::json j = nlohmann::json::parse(line, nullptr, false);
    if (j.is_discarded() || !j.is_object()) throw InputError(where, "expected a JSON object (a results log record)");
    if (line_no == 1) {
      if (!j.contains("mbl_results") || j["mbl_results"] != kFormat || !j.contains("jobs") ||
          !j["jobs"].is_number_unsigned())
        throw InputError(where, "expected a results log header {\"mbl_results\":1,\"jobs\":N,...}");
      jobs = j["jobs"].get<size_t>();
      log.header = std::move(j);
      continue;
    }
    if (!j.contains("job") || !j["job"].is_number_unsigned() || j["job"].get<size_t>() >= jobs)
      throw InputError(where, "expected \"job\": a job number below " + std::to_string(jobs));
    const size_t job = j["job"].get<size_t>();
    if (j.contains("result")) {
      if (!j["rank"].is_number_integer() || !j["wall_s"].is_number())
        throw InputError(where, "expected \"rank\" and \"wall_s\" beside the result");
      log.done[job] = {j.value("key", nlohmann::json()), std::move(j["result"]), j["rank"].get<int>(),
                       j["wall_s"].get<double>()};
      log.lost.erase(job);
    } else if (j.contains("started")) {
      const nlohmann::json& s = j["started"];
      if (!s.is_object() || !s.value("rank", nlohmann::json()).is_number_integer() ||
          !s.value("pid", nlohmann::json()).is_number_integer())
        throw InputError(where, "expected \"started\": {\"rank\": R, \"pid\": P}");
      if (!log.done.contains(job))
        log.lost[job] = {j.value("key", nlohmann::json()), s["rank"].get<int>(), s["pid"].get<int>()};
    } else {
      throw InputError(where, "expected a \"result\" or \"started\" record");
    }
  }
  if (log.header.is_null()) throw InputError({path, 1, 0}, "empty results log: expected its header line");
  return log;
}

ResultsLog::ResultsLog(std::string path, std::FILE* file) : path_(std::move(path)), file_(file, &std::fclose) {}

ResultsLog ResultsLog::Create(const std::string& path, const nlohmann::json& header) {
  std::error_code ec;
  if (std::filesystem::exists(path, ec))
    throw InputError({path, 0, 0}, "exists: a results log is never overwritten (--resume " + path +
                                       " continues it; remove it to start again)");
  std::FILE* file = std::fopen(path.c_str(), "wx");
  if (!file) throw InputError({path, 0, 0}, std::string("cannot create the results log: ") + std::strerror(errno));
  ResultsLog log(path, file);
  nlohmann::json h = header;
  h["mbl_results"] = kFormat;
  log.Append(h);
  return log;
}

ResultsLog ResultsLog::Resume(const std::string& path, const nlohmann::json& header,
                              const std::function<nlohmann::json(size_t)>& key_of) {
  const std::string text = ReadInputFile(path, "results log");
  LogContents prior = ParseResultsLog(text, path);
  nlohmann::json want = header;
  want["mbl_results"] = kFormat;
  if (const std::string d = FirstDifference(want, prior.header); !d.empty())
    throw InputError({path, 1, 0}, "the log is of another batch (" + d + ")");
  for (const auto& [job, done] : prior.done) {
    if (done.key != key_of(job))
      throw InputError({path, 0, 0}, "job " + std::to_string(job) + " is " + done.key.dump() + " in the log but " +
                                         key_of(job).dump() + " here: the log is of another batch");
  }
  // Cut a torn last line, so the records appended next start on a line of their own.
  const size_t keep = text.rfind('\n') + 1;
  std::error_code ec;
  if (keep < text.size()) std::filesystem::resize_file(path, keep, ec);
  std::FILE* file = ec ? nullptr : std::fopen(path.c_str(), "ab");
  if (!file)
    throw InputError({path, 0, 0}, "cannot append to the results log: " + (ec ? ec.message() : std::strerror(errno)));
  ResultsLog log(path, file);
  log.prior_ = std::move(prior);
  return log;
}

void ResultsLog::Append(const nlohmann::json& record) {
  const std::string line = record.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace) + "\n";
  if (std::fwrite(line.data(), 1, line.size(), file_.get()) != line.size() || std::fflush(file_.get()) != 0)
    throw std::runtime_error(path_ + ": cannot write the results log: " + std::strerror(errno));
}

void ResultsLog::Started(size_t job, const nlohmann::json& key, int rank, int pid) {
  Append({{"job", job}, {"key", key}, {"started", {{"rank", rank}, {"pid", pid}}}});
}

void ResultsLog::Finished(size_t job, const nlohmann::json& key, const nlohmann::json& result, int rank,
                          double wall_s) {
  Append({{"job", job}, {"key", key}, {"result", result}, {"rank", rank}, {"wall_s", wall_s}});
}

}  // namespace mbl::batch

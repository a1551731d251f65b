#pragma once
// A batch's results as JSON lines (jsonlines.org), so that nothing finished is lost: a header
// line naming the batch (its kind, every option that changes a result, the number of jobs), then
// a line when a job is handed out and one when it finishes, each flushed as it is written.
//   {"mbl_results":1,"batch":"eval","jobs":60,"config":{...}}
//   {"job":7,"key":{...},"started":{"rank":1,"pid":4242}}
//   {"job":7,"key":{...},"result":{...},"rank":1,"wall_s":0.84}
// A batch killed at any moment leaves every finished job and names the ones that were running;
// resuming it runs only what is missing. docs/cluster.md.
#include <cstddef>
#include <cstdio>
#include <functional>
#include <map>
#include <memory>
#include <nlohmann/json.hpp>
#include <string>

namespace mbl::batch {

struct LogContents {
  nlohmann::json header;
  struct Done {
    nlohmann::json key, result;
    int rank = 0;
    double wall_s = 0;
  };
  std::map<size_t, Done> done;
  struct Lost {
    nlohmann::json key;
    int rank = 0, pid = 0;
  };
  std::map<size_t, Lost> lost;  ///< handed out and never finished
};

/// Reads a results log. InputError naming the file and line for a line that is not a record (a
/// torn last line, written when the batch was killed, is ignored) and for a job number not below
/// the header's "jobs".
LogContents ReadResultsLog(const std::string& path);
/// The same for a log's text, `path` naming it in errors.
LogContents ParseResultsLog(const std::string& text, const std::string& path);

class ResultsLog {
 public:
  /// A new log at `path`: InputError when the file exists (a log is never overwritten) or
  /// cannot be created.
  static ResultsLog Create(const std::string& path, const nlohmann::json& header);
  /// Continues the log at `path`. InputError when its header is not `header` (naming the first
  /// thing that differs) or a job's key is not `key_of(job)`: the log is of another batch.
  static ResultsLog Resume(const std::string& path, const nlohmann::json& header,
                           const std::function<nlohmann::json(size_t)>& key_of);

  /// What the log held when resumed (empty when created).
  const LogContents& Prior() const { return prior_; }
  const std::string& Path() const { return path_; }

  void Started(size_t job, const nlohmann::json& key, int rank, int pid);
  void Finished(size_t job, const nlohmann::json& key, const nlohmann::json& result, int rank, double wall_s);

 private:
  ResultsLog(std::string path, std::FILE* file);
  void Append(const nlohmann::json& record);

  std::string path_;
  std::unique_ptr<std::FILE, int (*)(std::FILE*)> file_;
  LogContents prior_;
};

}  // namespace mbl::batch
